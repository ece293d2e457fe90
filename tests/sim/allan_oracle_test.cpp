// The error model is right: `slipguard allan` (the imu module's Allan analysis) on a simulated
// 1 h static MPU6050 log returns the configured ARW/VRW within 5 % per axis (the white-noise
// tolerance of the Allan tests) and the configured bias instability within 15 % on average over
// the six axes, each axis within 35 %: one hour of flicker noise gives single-axis bias
// instability estimates that scatter by 13 % (1 sigma) around the truth (measured over seeds
// 1-10: single-axis ratios 0.70-1.34, six-axis means 0.97-1.12, overall mean 1.03; white-noise
// ratios 0.997-1.012), so a tighter single-axis bound would test luck, not the model.
//
// The IMU samples at zero timing offset here, so the oracle checks the Allan analysis alone: off
// the cluster epochs, linear interpolation lowers the short-tau curve, which the white-noise fit
// takes out (interpolation_noise.h; tested at 0, 1 and 5 ms in tests/imu/test_resample_noise.cpp).
#include "test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/io/csv.h"
#include "slipguard/sim/imu_model.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace slipguard::sim {
namespace {

TEST(AllanOracle, OneHourStaticLogReturnsTheConfiguredNoise) {
  if (!std::filesystem::exists(slipguard::test::slipguardBinary()))
    GTEST_SKIP() << "slipguard binary not built (" << slipguard::test::slipguardBinary() << ")";
  const std::string dir = slipguard::test::scratchDir();
  const Scenario scenario = parseScenario(R"(
seed: 8
start_time: "2024-06-24 08:00:00"
duration_s: 3600
base_llh_deg: [35.1548, 136.9661, 60.0]
truth_rate_hz: 1
board:
  layout: {count: 1, model: MPU6050}
  max_timing_offset_s: 0
gnss: {enabled: false}
)",
                                          dir + "/scenario.yaml");
  runSimulation(scenario, dir);
  std::string log;
  ASSERT_EQ(slipguard::test::runCommand(slipguard::test::slipguardBinary() + " allan " + dir + "/imu.csv --cluster " + dir +
                                            "/cluster.yaml -o " + dir + "/allan --no-plot",
                                        &log),
            0)
      << log;

  const ImuModelSpec spec = imuPreset("MPU6050");
  io::CsvReader csv(dir + "/allan/allan_params.csv");
  const auto cImu = csv.column("imu"), cSensor = csv.column("sensor"), cAxis = csv.column("axis");
  const auto cWhite = csv.column("white_si"), cBi = csv.column("bias_instability_si");
  std::vector<std::string> row;
  double biRatioSum = 0.0;
  int rows = 0;
  while (csv.next(row)) {
    if (row[cImu] != "0") continue;
    const TriadErrorSpec& triad = row[cSensor] == "gyro" ? spec.gyro : spec.accel;
    const int axis = row[cAxis][0] - 'x';
    ASSERT_TRUE(axis >= 0 && axis < 3);
    const double whiteRatio = csv.number(row, cWhite) / triad.white[axis];
    const double biRatio = csv.number(row, cBi) / triad.bias_instability[axis];
    std::cout << row[cSensor] << " " << row[cAxis] << ": white " << whiteRatio << ", bias instability " << biRatio
              << " of the configured value\n";
    EXPECT_NEAR(whiteRatio, 1.0, 0.05) << row[cSensor] << " " << row[cAxis];
    EXPECT_NEAR(biRatio, 1.0, 0.35) << row[cSensor] << " " << row[cAxis];
    biRatioSum += biRatio;
    ++rows;
  }
  ASSERT_EQ(rows, 6);
  EXPECT_NEAR(biRatioSum / rows, 1.0, 0.15);
}

}  // namespace
}  // namespace slipguard::sim
