// A campaign's plan and its task markers: the plan reads back as written; a task is done only
// with a done marker of the same fingerprint and its output folder, running only while another
// open file holds its lock, failed with its reason; Slurm's array list; FNV-1a fingerprints.
#include "slipguard/io/campaign_plan.h"
#include "slipguard/io/campaign_slurm.h"
#include "slipguard/io/campaign_task_state.h"

#include "slipguard/core/error.h"
#include "test_support.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>

using namespace slipguard;

namespace {

io::CampaignManifest twoSessions(const std::string& dir, const std::string& mask) {
  io::CampaignManifest m;
  m.path = dir + "/m.yaml";
  m.slurm.memPerTask = "1G";
  m.sessions.push_back({"a", "rover: /r.obs\nelevation_mask_deg: " + mask + "\n", "/truth.csv", std::nullopt});
  m.sessions.push_back({"b", "rover: /s.obs\n", "", Eigen::Vector3d(-3978242.4348, 3382841.1715, 3649902.7667)});
  return m;
}

}  // namespace

TEST(CampaignPlan, ReadsBackAsWritten) {
  const std::string dir = test::scratchDir();
  const io::CampaignPlan p = io::writeCampaignPlan(twoSessions(dir, "15"), dir + "/c");
  const io::CampaignPlan q = io::readCampaignPlan(dir + "/c");
  EXPECT_EQ(q.dir, dir + "/c");
  EXPECT_EQ(q.manifest, dir + "/m.yaml");
  EXPECT_EQ(q.slurm.memPerTask, "1G");
  ASSERT_EQ(q.tasks.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(q.tasks[i].id, p.tasks[i].id);
    EXPECT_EQ(q.tasks[i].arguments, p.tasks[i].arguments);
    EXPECT_EQ(q.tasks[i].fingerprint, p.tasks[i].fingerprint);
  }
  EXPECT_EQ(q.tasks[0].arguments, (std::vector<std::string>{"solve", dir + "/c/.campaign/configs/a.yaml"}));
  EXPECT_EQ(test::readFile(dir + "/c/.campaign/configs/a.yaml"), "rover: /r.obs\nelevation_mask_deg: 15\n");
  EXPECT_EQ(q.sessions[0].truthCsv, "/truth.csv");
  ASSERT_TRUE(q.sessions[1].truthEcef);
  EXPECT_EQ(*q.sessions[1].truthEcef, Eigen::Vector3d(-3978242.4348, 3382841.1715, 3649902.7667));  // 17 digits: exact
  EXPECT_THROW(io::readCampaignPlan(dir), Error);
}

TEST(CampaignPlan, TaskStatesFromMarkers) {
  const std::string dir = test::scratchDir();
  io::CampaignPlan p = io::writeCampaignPlan(twoSessions(dir, "15"), dir + "/c");
  const io::CampaignTask& a = p.tasks[0];
  EXPECT_EQ(io::taskStatus(p, a).state, io::TaskState::Pending);
  EXPECT_FALSE(io::taskStatus(p, a).interrupted);

  // Running: the lock is held through another open file (as by a runner process).
  const int fd = ::open(io::taskMarker(p, a, "running").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  EXPECT_EQ(io::taskStatus(p, a).state, io::TaskState::Running);
  EXPECT_EQ(io::taskStatus(p, a, true).state, io::TaskState::Pending);  // the runner itself
  ::close(fd);  // the runner died: the kernel released the lock, the marker file stays
  EXPECT_EQ(io::taskStatus(p, a).state, io::TaskState::Pending);
  EXPECT_TRUE(io::taskStatus(p, a).interrupted);
  std::filesystem::remove(io::taskMarker(p, a, "running"));

  io::writeTaskMarker(io::taskMarker(p, a, "failed"), a.fingerprint, 1.5, "exit code 1");
  const io::TaskStatus failed = io::taskStatus(p, a);
  EXPECT_EQ(failed.state, io::TaskState::Failed);
  EXPECT_EQ(failed.reason, "exit code 1");
  EXPECT_DOUBLE_EQ(failed.seconds, 1.5);

  // Done needs the marker and the output folder.
  io::writeTaskMarker(io::taskMarker(p, a, "done"), a.fingerprint, 2.25, "", 1798088343.125);
  EXPECT_EQ(io::taskStatus(p, a).state, io::TaskState::Failed);
  std::filesystem::create_directories(io::taskOutputDir(p, a));
  EXPECT_EQ(io::taskStatus(p, a).state, io::TaskState::Done);
  EXPECT_DOUBLE_EQ(io::taskStatus(p, a).seconds, 2.25);
  EXPECT_DOUBLE_EQ(io::taskStatus(p, a).startedUnix, 1798088343.125);

  // The manifest changed the session's configuration: those markers are another plan's.
  p = io::writeCampaignPlan(twoSessions(dir, "10"), dir + "/c");
  EXPECT_NE(p.tasks[0].fingerprint, a.fingerprint);
  EXPECT_EQ(io::taskStatus(p, p.tasks[0]).state, io::TaskState::Pending);
  EXPECT_EQ(io::taskStatus(p, p.tasks[1]).state, io::TaskState::Pending);
}

// The runners start the tasks with the largest inputs first (a long task last would end a
// pool's run alone on one core).
TEST(CampaignPlan, LargestInputsFirst) {
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/small.obs", std::string(100, 'x'));
  test::writeFile(dir + "/big.obs", std::string(5000, 'x'));
  test::writeFile(dir + "/imu.csv", std::string(20000, 'x'));
  io::CampaignManifest m;
  m.path = dir + "/m.yaml";
  m.sessions.push_back({"s", "rover: " + dir + "/small.obs\nbase: " + dir + "/small.obs\nnav: [" + dir + "/small.obs]\n", "", {}});
  m.sessions.push_back({"b", "rover: " + dir + "/big.obs\nbase: " + dir + "/missing.obs\n", "", {}});
  m.sessions.push_back({"i", "rover: " + dir + "/small.obs\nimu: " + dir + "/imu.csv\ncluster: " + dir + "/big.obs\n", "", {}});
  m.sessions.push_back({"t", "rover: " + dir + "/small.obs\nbase: " + dir + "/small.obs\nnav: " + dir + "/small.obs\n", "", {}});
  const io::CampaignPlan p = io::writeCampaignPlan(m, dir + "/c");
  EXPECT_EQ(p.tasks[0].inputBytes, 300u);
  EXPECT_EQ(p.tasks[1].inputBytes, 5000u);   // a missing file counts 0 (its task fails with the reason)
  EXPECT_EQ(p.tasks[2].inputBytes, 20100u);  // the IMU log counts, the cluster description not
  EXPECT_EQ(io::readCampaignPlan(dir + "/c").tasks[2].inputBytes, 20100u);
  EXPECT_EQ(io::largestFirst(p.tasks, {0, 1, 2, 3}), (std::vector<std::size_t>{2, 1, 0, 3}));
  EXPECT_EQ(io::largestFirst(p.tasks, {3, 0}), (std::vector<std::size_t>{3, 0}));
}

TEST(CampaignPlan, SlurmArrayListAndFingerprint) {
  EXPECT_EQ(io::slurmArrayList({0, 1, 2, 3, 5, 7, 8}), "0-3,5,7-8");
  EXPECT_EQ(io::slurmArrayList({4, 2, 2, 9}), "2,4,9");
  EXPECT_EQ(io::slurmArrayList({6}), "6");
  // FNV-1a 64 reference values (the algorithm's published test vectors).
  EXPECT_EQ(io::fingerprintOf(""), "cbf29ce484222325");
  EXPECT_EQ(io::fingerprintOf("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(io::fingerprintOf("foobar"), "85944171f73967e8");
}
