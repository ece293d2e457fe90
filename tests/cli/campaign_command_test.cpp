// `slipguard campaign` with the local pool, end to end through the binary: eight sessions (four
// real, three simulated, one bad file) with -j 2 and with -j 1 give the same outputs byte for
// byte; the bad session fails with its reason in `campaign status` while the others finish; a
// rerun runs only what is not done; a task whose worker is killed mid-run leaves nothing that
// counts as done and reruns alone on resume.
#include "cli/campaign_test_inputs.h"
#include "test_support.h"

#include "slipguard/io/campaign_task_state.h"
#include "slipguard/io/child_process.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

using namespace slipguard;

namespace {

namespace fs = std::filesystem;

#define REQUIRE_CAMPAIGN_DATA(shared)                                                              \
  SLIPGUARD_REQUIRE_SHARED(shared##_n, "nagoya_static");                                           \
  SLIPGUARD_REQUIRE_SHARED(shared##_g, "geonet_0759_3040");                                        \
  SLIPGUARD_REQUIRE_SHARED(shared##_s, "sept_3034");                                               \
  SLIPGUARD_REQUIRE_SHARED(shared##_c, "cssrlib_078");                                             \
  const std::string shared = test::sharedDataDir()

fs::file_time_type mtime(const std::string& path) { return fs::last_write_time(path); }

// The most tasks of a campaign folder that ran at the same time (from their markers' start
// times and durations; needs no clock of this test, so no speed of the machine).
int mostAtOnce(const std::string& dir) {
  const io::CampaignPlan plan = io::readCampaignPlan(dir);
  std::vector<std::pair<double, int>> events;  // (time, +1 start / -1 end); ends sort first
  for (const io::CampaignTask& t : plan.tasks) {
    const io::TaskStatus s = io::taskStatus(plan, t);
    EXPECT_GT(s.startedUnix, 0.0) << t.id;
    events.emplace_back(s.startedUnix, 1);
    events.emplace_back(s.startedUnix + s.seconds, -1);
  }
  std::sort(events.begin(), events.end());
  int now = 0, most = 0;
  for (const auto& e : events) most = std::max(most, now += e.second);
  return most;
}

}  // namespace

TEST(CampaignCommand, PoolOfTwoMatchesOneProcessAndOnlyTheBadSessionFails) {
  REQUIRE_CAMPAIGN_DATA(shared);
  const std::string dir = test::scratchDir();
  ASSERT_EQ(test::writeCampaignInputs(dir, shared), "");
  const std::string campaign = test::slipguardBinary() + " campaign " + dir + "/campaign.yaml";
  std::string log;
  // A failed task makes the campaign exit 1, after the others finished.
  ASSERT_EQ(test::runCommand(test::withSourcePlotScripts(campaign + " -o " + dir + "/j2 --local -j 2"), &log), 1) << log;
  EXPECT_NE(log.find("campaign: 8 tasks: 0 done already, 0 running elsewhere, 8 to run"), std::string::npos) << log;
  EXPECT_NE(log.find("campaign: 7 done, 0 running, 1 failed, 0 pending"), std::string::npos) << log;
  EXPECT_NE(log.find("1 of 8 tasks failed (the others finished)"), std::string::npos) << log;
  ASSERT_EQ(test::runCommand(campaign + " -o " + dir + "/j1 -j 1 --no-plot", &log), 1) << log;

  for (const std::string& name : test::campaignSessionNames(false)) test::expectSameSessionOutputs(dir + "/j2", dir + "/j1", name);
  EXPECT_EQ(mostAtOnce(dir + "/j2"), 2);  // the pool ran two at a time, never more
  EXPECT_EQ(mostAtOnce(dir + "/j1"), 1);
  EXPECT_FALSE(fs::exists(dir + "/j2/bad"));  // a failed task leaves no output folder
  EXPECT_FALSE(fs::exists(dir + "/j2/.campaign/work/bad"));
  const std::string summary = test::readFile(dir + "/j2/campaign_summary.csv");
  EXPECT_EQ(test::withoutTimeColumn(summary), test::withoutTimeColumn(test::readFile(dir + "/j1/campaign_summary.csv")));
  EXPECT_TRUE(fs::exists(dir + "/j2/campaign_summary.png"));
  EXPECT_FALSE(fs::exists(dir + "/j1/campaign_summary.png"));  // --no-plot
  std::cout << summary;
  // Rows as measured (solve's own figures; RMS scored against the manifest's truth).
  EXPECT_NE(summary.find("session,status,epochs,fixed,fixed_pct,slips_repaired,slips_new_arc,h_rms_m,v_rms_m,solve_s\n"), std::string::npos);
  EXPECT_NE(summary.find("\nnagoya,done,301,301,100.00,0,0,0.0013,0.0018,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\ngeonet,done,120,114,95.00,0,0,0.0091,0.0197,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nsept,done,360,360,100.00,9,43,,,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nbad,failed,,,,,,,,"), std::string::npos) << summary;
  const std::string json = test::readFile(dir + "/j2/campaign_summary.json");
  EXPECT_NE(json.find("{\"session\":\"sim_static_imu\",\"status\":\"done\",\"epochs\":121,\"fixed\":121"), std::string::npos) << json;

  // status: each task's state; the failed one with its reason and the tail of its log.
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " campaign status " + dir + "/j2", &log), 0) << log;
  EXPECT_NE(log.find("8 tasks: 7 done, 0 running, 1 failed, 0 pending"), std::string::npos) << log;
  EXPECT_NE(log.find("bad             failed   exit code 1 after"), std::string::npos) << log;
  EXPECT_NE(log.find("| slipguard: error: " + dir + "/bad_rover.obs: rover and base have no epoch in common"),
            std::string::npos) << log;
  EXPECT_NE(log.find("sim_static_imu  done"), std::string::npos) << log;

  // A rerun runs only what is not done: the failed task (it fails again), nothing else touched.
  const auto before = mtime(dir + "/j2/nagoya/solution.pos");
  ASSERT_EQ(test::runCommand(campaign + " -o " + dir + "/j2 -j 2 --no-plot", &log), 1) << log;
  EXPECT_NE(log.find("8 tasks: 7 done already, 0 running elsewhere, 1 to run"), std::string::npos) << log;
  EXPECT_EQ(log.find("nagoya done"), std::string::npos) << log;
  EXPECT_EQ(mtime(dir + "/j2/nagoya/solution.pos"), before);
}

// The worker of one task is killed (SIGKILL, no chance to clean up) while its solve runs: the
// task is left pending (interrupted) with no output folder, the others finish, and a resume
// runs that task alone, with the same outputs as a solve of its configuration on its own.
TEST(CampaignCommand, KilledTaskRerunsAloneOnResume) {
  REQUIRE_CAMPAIGN_DATA(shared);
  const std::string dir = test::scratchDir();
  ASSERT_EQ(test::writeCampaignInputs(dir, shared), "");
  const std::string out = dir + "/c", log1 = dir + "/first.log";
  const pid_t campaign = io::startChild({test::slipguardBinary(), "campaign", dir + "/campaign_good.yaml", "-o", out, "-j", "2",
                                         "--no-plot"}, {log1, true});
  // nagoya (the first task, ~1 s) is running once its worker wrote the solve's pid.
  const std::string marker = out + "/.campaign/state/nagoya.running";
  pid_t runner = 0;
  for (int i = 0; i < 3000 && runner == 0; ++i) {
    std::ifstream in(marker);
    std::string key, child;
    long pid = 0;
    if (in >> key >> pid >> child && key == "runner" && child == "child") runner = static_cast<pid_t>(pid);
    else std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GT(runner, 0) << test::readFile(log1);
  std::string status;
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " campaign status " + out, &status), 0) << status;
  EXPECT_NE(status.find("nagoya          running  runner " + std::to_string(runner) + " on "), std::string::npos) << status;
  ASSERT_EQ(::kill(runner, SIGKILL), 0);
  const io::ChildExit first = io::waitChild(campaign);
  std::string log = test::readFile(log1);
  EXPECT_EQ(first.exitCode, 1) << log;
  EXPECT_NE(log.find("nagoya pending"), std::string::npos) << log;
  EXPECT_NE(log.find("6 done, 0 running, 0 failed, 1 pending"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out + "/nagoya"));
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " campaign status " + out, &log), 0) << log;
  EXPECT_NE(log.find("nagoya          pending  interrupted"), std::string::npos) << log;

  const auto before = mtime(out + "/sept/solution.pos");
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " campaign " + dir + "/campaign_good.yaml -o " + out + " -j 2 --no-plot", &log), 0)
      << log;
  EXPECT_NE(log.find("7 tasks: 6 done already, 0 running elsewhere, 1 to run"), std::string::npos) << log;
  EXPECT_NE(log.find("campaign: nagoya done in"), std::string::npos) << log;
  EXPECT_NE(log.find("7 done, 0 running, 0 failed, 0 pending"), std::string::npos) << log;
  EXPECT_EQ(mtime(out + "/sept/solution.pos"), before);
  EXPECT_FALSE(fs::exists(out + "/.campaign/work/nagoya"));

  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/.campaign/configs/nagoya.yaml --out " + dir + "/alone/nagoya", &log), 0) << log;
  test::expectSameSessionOutputs(out, dir + "/alone", "nagoya");
}

// Bad manifests stop before any task runs, naming the file, the line and what is wrong.
TEST(CampaignCommand, BadManifestIsRefusedWithItsLine) {
  const std::string dir = test::scratchDir();
  std::string log;
  test::writeFile(dir + "/dup.yaml", "sessions:\n  - {name: a, rover: r.obs}\n  - {name: a, rover: s.obs}\n");
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " campaign " + dir + "/dup.yaml -o " + dir + "/c", &log), 1) << log;
  EXPECT_NE(log.find("dup.yaml:3: session name 'a' given twice (also on line 2)"), std::string::npos) << log;
  test::writeFile(dir + "/key.yaml", "defaults: {elevaton_mask_deg: 10}\nsessions:\n  - {name: a, rover: r.obs}\n");
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " campaign " + dir + "/key.yaml -o " + dir + "/c", &log), 1) << log;
  EXPECT_NE(log.find("key.yaml:1: unknown key 'elevaton_mask_deg'"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir + "/c"));
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " campaign status " + dir, &log), 1) << log;
  EXPECT_NE(log.find("not a campaign folder"), std::string::npos) << log;
  // --slurm where there is no Slurm: the submission's failure is named; -j is the local pool's.
  test::writeFile(dir + "/one.yaml", "sessions:\n  - {name: a, rover: r.obs, base: b.obs, nav: n.nav}\n");
  EXPECT_EQ(test::runCommand("PATH=/nonexistent " + test::slipguardBinary() + " campaign " + dir + "/one.yaml -o " + dir +
                             "/s --slurm", &log), 1) << log;
  EXPECT_NE(log.find("cannot start sbatch (output to " + dir + "/s/.campaign/slurm/sbatch.out): No such file or directory "
                     "(--slurm needs Slurm's sbatch and squeue on PATH)"), std::string::npos) << log;
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " campaign " + dir + "/one.yaml -o " + dir + "/s --slurm -j 2", &log), 1) << log;
  EXPECT_NE(log.find("excludes --slurm"), std::string::npos) << log;
}
