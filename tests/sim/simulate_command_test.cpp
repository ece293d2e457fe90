// `slipguard simulate` from the command line: a good scenario writes every output and prints
// the summary; a bad one exits non-zero with file:line and writes nothing; a failure half-way
// (a listed slip on a carrier the scenario does not simulate is found only once the GNSS side
// starts) leaves no outputs either. The ADIS16465 preset writes SI logs.
#include "sim_test_scenarios.h"
#include "test_support.h"

#include "slipguard/core/error.h"
#include "slipguard/imu/cluster_description.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace slipguard::sim {
namespace {

namespace fs = std::filesystem;

TEST(SimulateCommand, WritesOutputsAndSummary) {
  if (!fs::exists(slipguard::test::slipguardBinary())) GTEST_SKIP() << "slipguard binary not built";
  const std::string dir = slipguard::test::scratchDir();
  slipguard::test::writeFile(dir + "/s.yaml", test::gnssDriveScenario(true, 60.0, "", 2));
  std::string out;
  ASSERT_EQ(slipguard::test::runCommand(slipguard::test::slipguardBinary() + " simulate " + dir + "/s.yaml -o " + dir + "/out", &out), 0)
      << out;
  for (const char* f : {"imu.csv", "imu_bias_truth.csv", "cluster.yaml", "calib_imu0.yaml", "calib_imu1.yaml", "truth.csv", "brdc.nav", "rover.obs",
                        "base.obs", "slips_truth.csv", "scenario.yaml"})
    EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  EXPECT_FALSE(fs::exists(dir + "/out/.simulate_partial"));
  EXPECT_NE(out.find("gnss epochs: 61"), std::string::npos) << out;
  EXPECT_NE(out.find("imu samples: 12002"), std::string::npos) << out;
}

TEST(SimulateCommand, BadScenarioExitsNonZeroAndWritesNothing) {
  if (!fs::exists(slipguard::test::slipguardBinary())) GTEST_SKIP() << "slipguard binary not built";
  const std::string dir = slipguard::test::scratchDir();
  slipguard::test::writeFile(dir + "/bad.yaml", "start_time: \"2024-06-24 08:25:00\"\nduration_s: 10\nbase_llh_deg: [35, 137]\n");
  std::string out;
  EXPECT_EQ(slipguard::test::runCommand(slipguard::test::slipguardBinary() + " simulate " + dir + "/bad.yaml -o " + dir + "/out", &out), 1);
  EXPECT_NE(out.find("bad.yaml:3: 'base_llh_deg': expected a list of 3 numbers"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  EXPECT_NE(slipguard::test::runCommand(slipguard::test::slipguardBinary() + " simulate " + dir + "/missing.yaml -o " + dir + "/out"), 0);
}

TEST(SimulateCommand, FailureHalfWayLeavesNoOutputs) {
  const std::string dir = slipguard::test::scratchDir();
  std::string text = test::gnssDriveScenario(false, 20.0);
  text += "slips: {listed: [{time_s: 5, sat: G04, signal: L5Q, cycles: 2}]}\n";  // GPS here is L1C/L2W only
  const Scenario scenario = parseScenario(text, dir + "/s.yaml");
  EXPECT_THROW(runSimulation(scenario, dir + "/out"), Error);
  EXPECT_TRUE(fs::is_empty(dir + "/out"));
}

TEST(SimulateCommand, AdisPresetWritesSiLogs) {
  const std::string dir = slipguard::test::scratchDir();
  std::string text = test::gnssDriveScenario(false, 5.0);
  text.replace(text.find("model: MPU6050"), 14, "model: ADIS16465");
  text.replace(text.find("gnss:\n"), 6, "gnss:\n  enabled: false\n");
  runSimulation(parseScenario(text, dir + "/s.yaml"), dir);
  const imu::ClusterDescription c = imu::readClusterDescription(dir + "/cluster.yaml");
  ASSERT_EQ(c.imus.size(), 1u);
  EXPECT_EQ(c.imus[0].model, "ADIS16465");
  EXPECT_EQ(c.imus[0].units, imu::ImuUnits::Si);
  EXPECT_TRUE(c.imus[0].calibration.has_value());
  EXPECT_FALSE(fs::exists(dir + "/rover.obs"));
}

}  // namespace
}  // namespace slipguard::sim
