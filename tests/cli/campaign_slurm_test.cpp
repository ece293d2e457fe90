// `slipguard campaign --slurm` on a one-node Slurm cluster started by the test on this machine
// (tests/cli/slurm_test_cluster.h): the array job's outputs are byte for byte those of the local
// pool, the bad session fails with its reason while the others finish, and an element cancelled
// with scancel mid-run reruns alone when the campaign is resumed.
#include "cli/campaign_test_inputs.h"
#include "cli/slurm_test_cluster.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

using namespace slipguard;

namespace {

namespace fs = std::filesystem;

std::string jobIdIn(const std::string& log) {
  std::smatch m;
  return std::regex_search(log, m, std::regex("Slurm job ([0-9]+), array")) ? m[1].str() : std::string();
}

}  // namespace

TEST(CampaignSlurm, ArrayJobMatchesLocalPoolAndScancelledTaskRerunsAlone) {
  for (const char* folder : {"nagoya_static", "geonet_0759_3040", "sept_3034", "cssrlib_078"})
    if (test::sharedData(folder).empty()) GTEST_SKIP() << "shared data '" << folder << "' not found under " << test::sharedDataDir();
  if (!test::SlurmTestCluster::installed())
    GTEST_SKIP() << "Slurm is not installed (Debian packages slurm-wlm and munge; tools/install-deps.sh installs them)";
  const std::string dir = test::scratchDir();
  ASSERT_EQ(test::writeCampaignInputs(dir, test::sharedDataDir()), "");
  const test::SlurmTestCluster cluster;
  ASSERT_TRUE(cluster.up()) << cluster.problem();
  const std::string slipguard = test::slipguardBinary();
  std::string log;

  ASSERT_EQ(test::runCommand(slipguard + " campaign " + dir + "/campaign.yaml -o " + dir + "/local -j 2 --no-plot", &log), 1) << log;
  // Memory per task from the manifest (slurm.mem_per_task), the time limit from the command line.
  ASSERT_EQ(test::runCommand(cluster.env() + slipguard + " campaign " + dir + "/campaign.yaml -o " + dir +
                                 "/slurm --slurm --time 00:05:00 --wait --no-plot", &log), 1) << log;
  EXPECT_NE(log.find(", array 0-7 (recorded in"), std::string::npos) << log;
  EXPECT_NE(log.find("7 done, 0 running, 1 failed, 0 pending"), std::string::npos) << log;
  const std::string job = jobIdIn(log);
  ASSERT_FALSE(job.empty()) << log;
  EXPECT_EQ(test::readFile(dir + "/slurm/.campaign/slurm/jobs.txt").rfind(job + " array=0-7 submitted=", 0), 0u);
  ASSERT_EQ(test::runCommand(cluster.env() + "scontrol show job " + job, &log), 0) << log;
  EXPECT_NE(log.find("TimeLimit=00:05:00"), std::string::npos) << log;
  EXPECT_NE(log.find("MinMemoryNode=1000M"), std::string::npos) << log;
  EXPECT_NE(log.find("JobName=slipguard-campaign"), std::string::npos) << log;
  for (const std::string& name : test::campaignSessionNames(false))
    test::expectSameSessionOutputs(dir + "/local", dir + "/slurm", name);
  EXPECT_EQ(test::withoutTimeColumn(test::readFile(dir + "/local/campaign_summary.csv")),
            test::withoutTimeColumn(test::readFile(dir + "/slurm/campaign_summary.csv")));
  ASSERT_EQ(test::runCommand(slipguard + " campaign status " + dir + "/slurm", &log), 0) << log;
  EXPECT_NE(log.find("8 tasks: 7 done, 0 running, 1 failed, 0 pending; last Slurm job " + job), std::string::npos) << log;
  EXPECT_NE(log.find("rover and base have no epoch in common"), std::string::npos) << log;

  // Submitted without waiting; nagoya (element 0, ~1 s) is cancelled once its solve runs.
  const std::string out = dir + "/cancel";
  ASSERT_EQ(test::runCommand(cluster.env() + slipguard + " campaign " + dir + "/campaign_good.yaml -o " + out + " --slurm", &log), 0) << log;
  const std::string cancelJob = jobIdIn(log);
  ASSERT_FALSE(cancelJob.empty()) << log;
  bool running = false;
  for (int i = 0; i < 6000 && !running; ++i) {  // up to 30 s for the scheduler to start it
    std::ifstream in(out + "/.campaign/state/nagoya.running");
    std::string key, child;
    long pid = 0;
    running = in >> key >> pid >> child && child == "child";
    if (!running) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(running) << test::readFile(out + "/.campaign/slurm/" + cancelJob + "_0.out");
  ASSERT_EQ(test::runCommand(cluster.env() + "scancel " + cancelJob + "_0", &log), 0) << log;
  bool ended = false;
  for (int i = 0; i < 480 && !ended; ++i) {  // up to 120 s for the other elements
    ended = test::runCommand(cluster.env() + "squeue --noheader --jobs=" + cancelJob, &log) != 0 || log.empty();
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  ASSERT_TRUE(ended) << log;
  ASSERT_EQ(test::runCommand(slipguard + " campaign status " + out, &log), 0) << log;
  std::cout << log;
  EXPECT_NE(log.find("7 tasks: 6 done, 0 running, "), std::string::npos) << log;
  EXPECT_EQ(log.find("nagoya          done"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out + "/nagoya"));
  // Not waited for, the summary is written by the element that ended last (every task ended).
  const std::string summary = test::readFile(out + "/campaign_summary.csv");
  EXPECT_NE(summary.find("\nsept,done,360,360,100.00,9,43,,,"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("\nnagoya,done"), std::string::npos) << summary;

  const auto before = fs::last_write_time(out + "/sept/solution.pos");
  ASSERT_EQ(test::runCommand(cluster.env() + slipguard + " campaign " + dir + "/campaign_good.yaml -o " + out +
                                 " --slurm --wait --no-plot", &log), 0) << log;
  EXPECT_NE(log.find("7 tasks: 6 done already, 0 running elsewhere, 1 to run"), std::string::npos) << log;
  EXPECT_NE(log.find(", array 0 (recorded in"), std::string::npos) << log;
  EXPECT_NE(log.find("7 done, 0 running, 0 failed, 0 pending"), std::string::npos) << log;
  EXPECT_EQ(fs::last_write_time(out + "/sept/solution.pos"), before);
  test::expectSameSessionOutputs(dir + "/local", out, "nagoya");
}
