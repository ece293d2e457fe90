// IMU faults of a scenario (board.faults): the keys and their errors, and what a fault does to
// the log and to the bias truth, against the same scenario without it (each IMU has its own
// random stream, so the healthy and the faulty runs share their noise sample for sample).
#include "sim_test_scenarios.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/sim/imu_cluster_simulator.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <map>
#include <vector>

namespace slipguard::sim {
namespace {

constexpr double kDph = constants::kDegToRad / 3600.0;
constexpr double kMg = 1e-3 * constants::kStandardGravity;

// 20 s of a 3-IMU board (IMU 1 turned 90 deg about z) standing then driving; no GNSS.
std::string board(const std::string& faults) {
  std::string s = R"(
seed: 5
start_time: "2024-06-24 08:25:00"
duration_s: 20
base_llh_deg: [35.0, 137.0, 50.0]
trajectory:
  - {type: static, duration_s: 8}
  - {type: straight, duration_s: 12, speed_mps: 8, blend_s: 6}
gnss: {enabled: false}
board:
  imus:
    - {id: 0, position_m: [0.005, 0.005, 0]}
    - {id: 1, position_m: [-0.005, 0.005, 0], R_board_sensor: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]}
    - {id: 4, position_m: [0, -0.005, 0]}
)";
  if (!faults.empty()) s += "  faults:\n" + faults;
  return s;
}

std::string errorOf(const std::string& faults) {
  try {
    parseScenario(board(faults), "bad.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

struct SimRun {
  std::map<int, std::vector<ImuRow>> rows;
  std::map<int, std::vector<BiasTruthRow>> bias;
};

SimRun simulate(const std::string& faults) {
  const Scenario scenario = parseScenario(board(faults), "s.yaml");
  const Trajectory trajectory = makeTrajectory(scenario);
  ImuClusterSimulator sim(scenario, trajectory);
  SimRun run;
  sim.run([&](const ImuRow& r) { run.rows[r.imu].push_back(r); },
          [&](const BiasTruthRow& b) { run.bias[b.imu].push_back(b); });
  return run;
}

double secondsOf(const Scenario& s, const GpsTime& t) { return t - s.start; }

TEST(ImuFaults, KeysAreParsedInDatasheetUnits) {
  const Scenario s = parseScenario(board("    - {imu: 4, start_s: 12.5, type: bias_step, gyro_dph: [0, 0, 500], accel_mg: [2, 0, -1]}\n"
                                         "    - {imu: 1, start_s: 3, type: stuck}\n"),
                                   "ok.yaml");
  ASSERT_EQ(s.board.faults.size(), 2u);
  const ImuFaultSpec& step = s.board.faults[0];
  EXPECT_EQ(step.imu, 4);
  EXPECT_EQ(step.type, ImuFaultSpec::Type::BiasStep);
  EXPECT_DOUBLE_EQ(step.start_s, 12.5);
  EXPECT_NEAR(step.gyro_step_rps.z(), 500.0 * kDph, 1e-15);
  EXPECT_NEAR(step.accel_step_mps2.x(), 2.0 * kMg, 1e-15);
  EXPECT_NEAR(step.accel_step_mps2.z(), -1.0 * kMg, 1e-15);
  EXPECT_EQ(s.board.faults[1].type, ImuFaultSpec::Type::Stuck);
  EXPECT_EQ(s.board.faults[1].imu, 1);
  // Only the accel, or only the gyro.
  EXPECT_EQ(errorOf("    - {imu: 0, start_s: 1, type: bias_step, accel_mg: [0, 0, 3]}\n"), "");
}

TEST(ImuFaults, BadFaultsAreNamedWithTheirLine) {
  EXPECT_NE(errorOf("    - {imu: 2, start_s: 5, type: stuck}\n").find("bad.yaml:16: board.faults: no IMU with id 2 on the board (ids: 0, 1, 4)"),
            std::string::npos)
      << errorOf("    - {imu: 2, start_s: 5, type: stuck}\n");
  EXPECT_NE(errorOf("    - {imu: 0.5, start_s: 5, type: stuck}\n").find("no IMU with id 0.5"), std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, start_s: 5, type: frozen}\n").find("unknown fault type 'frozen' (expected stuck or bias_step)"),
            std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, start_s: -1, type: stuck}\n").find("start_s must be in [0, duration_s) = [0, 20), got -1"),
            std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, start_s: 20, type: stuck}\n").find("start_s must be in [0, duration_s)"), std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, start_s: soon, type: stuck}\n").find("start_s"), std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, type: stuck}\n").find("start_s"), std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, start_s: 5, type: stuck, gyro_dph: [0, 0, 1]}\n").find("a 'stuck' fault takes no gyro_dph"),
            std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, start_s: 5, type: bias_step}\n").find("needs a non-zero gyro_dph or accel_mg"), std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, start_s: 5, type: bias_step, gyro_dph: [0, 500]}\n").find("'gyro_dph': expected a list of 3"),
            std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, start_s: 5, type: stuck}\n    - {imu: 0, start_s: 9, type: stuck}\n").find("IMU 0 is already stuck"),
            std::string::npos);
  EXPECT_NE(errorOf("    - {imu: 0, start_s: 5, type: stuck, gyro: 1}\n").find("unknown key 'gyro'"), std::string::npos);
  EXPECT_NE(errorOf("    {imu: 0, start_s: 5, type: stuck}\n").find("board.faults: expected a list"), std::string::npos);
}

TEST(ImuFaults, StuckImuRepeatsItsLastSampleAndLeavesTheOthersAlone) {
  const SimRun healthy = simulate("");
  const SimRun faulty = simulate("    - {imu: 1, start_s: 10, type: stuck}\n");
  const Scenario s = parseScenario(board(""), "s.yaml");
  const auto& h = healthy.rows.at(1);
  const auto& f = faulty.rows.at(1);
  ASSERT_EQ(h.size(), f.size());
  std::size_t first = 0;
  while (secondsOf(s, f[first].time) < 10.0) ++first;
  ASSERT_GT(first, 0u);
  for (std::size_t k = 0; k < first; ++k) ASSERT_EQ(f[k].sample.gyroCounts, h[k].sample.gyroCounts) << k;
  std::size_t changedInHealthy = 0;
  for (std::size_t k = first; k < f.size(); ++k) {
    ASSERT_EQ(f[k].sample.gyroCounts, f[first - 1].sample.gyroCounts) << k;
    ASSERT_EQ(f[k].sample.accelCounts, f[first - 1].sample.accelCounts) << k;
    ASSERT_EQ(f[k].time, h[k].time);
    changedInHealthy += h[k].sample.accelCounts != h[first - 1].sample.accelCounts;
  }
  EXPECT_GT(changedInHealthy, (f.size() - first) / 2);  // the healthy IMU does move on
  for (int other : {0, 4}) {
    ASSERT_EQ(healthy.rows.at(other).size(), faulty.rows.at(other).size());
    for (std::size_t k = 0; k < healthy.rows.at(other).size(); ++k)
      ASSERT_EQ(healthy.rows.at(other)[k].sample.accelCounts, faulty.rows.at(other)[k].sample.accelCounts) << other;
    EXPECT_EQ(faulty.bias.at(other).size(), 21u);  // 0..20 s
  }
  // No bias truth while stuck: rows up to 9 s (the 10 s sample falls its timing offset after 10 s).
  ASSERT_EQ(faulty.bias.at(1).size(), 10u);
  EXPECT_DOUBLE_EQ(secondsOf(s, faulty.bias.at(1).back().time), 9.0);
}

TEST(ImuFaults, StuckFromTheStartHoldsTheFirstSample) {
  const SimRun faulty = simulate("    - {imu: 0, start_s: 0, type: stuck}\n");
  for (const ImuRow& r : faulty.rows.at(0)) ASSERT_EQ(r.sample.accelCounts, faulty.rows.at(0).front().sample.accelCounts);
  EXPECT_EQ(faulty.bias.count(0), 0u);
}

TEST(ImuFaults, BiasStepShiftsTheOutputAndTheBiasTruthByTheStepInTheBoardFrame) {
  // IMU 1 is turned 90 deg about z: sensor = R_bs^T board with R_bs = [[0,-1,0],[1,0,0],[0,0,1]],
  // so a board-frame step on x shows on the sensor's -y axis.
  const Eigen::Vector3d gyroBoard(300.0 * kDph, 0.0, -500.0 * kDph), accelBoard(0.0, 0.0, 5.0 * kMg);
  const SimRun healthy = simulate("");
  const SimRun faulty = simulate("    - {imu: 1, start_s: 10, type: bias_step, gyro_dph: [300, 0, -500], accel_mg: [0, 0, 5]}\n");
  const Scenario s = parseScenario(board(""), "s.yaml");
  const auto& h = healthy.rows.at(1);
  const auto& f = faulty.rows.at(1);
  ASSERT_EQ(h.size(), f.size());
  Eigen::Vector3d gyroShift = Eigen::Vector3d::Zero(), accelShift = Eigen::Vector3d::Zero();
  std::size_t after = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (secondsOf(s, f[k].time) < 10.0) {
      ASSERT_EQ(f[k].sample.gyroCounts, h[k].sample.gyroCounts) << k;
      continue;
    }
    gyroShift += f[k].sample.gyro - h[k].sample.gyro;
    accelShift += f[k].sample.accel - h[k].sample.accel;
    ++after;
  }
  ASSERT_GT(after, 900u);
  gyroShift /= static_cast<double>(after);
  accelShift /= static_cast<double>(after);
  const Eigen::Matrix3d R = s.board.imus[1].R_board_sensor;
  // Identical noise in both runs: the difference is the step plus re-rounding, a fraction of an
  // LSB (0.0153 deg/s, 0.122 mg) per sample that averages down over ~1000 samples.
  const Eigen::Vector3d gyroSensor = R.transpose() * gyroBoard, accelSensor = R.transpose() * accelBoard;
  EXPECT_NEAR(gyroSensor.y(), -300.0 * kDph, 1e-12);  // the frame, spelled out
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(gyroShift[a], gyroSensor[a], 10.0 * kDph) << a;
    EXPECT_NEAR(accelShift[a], accelSensor[a], 0.02 * kMg) << a;
  }
  // The bias truth moves by exactly the board-frame step, from the first row at or after 10 s.
  const auto& hb = healthy.bias.at(1);
  const auto& fb = faulty.bias.at(1);
  ASSERT_EQ(hb.size(), fb.size());
  for (std::size_t k = 0; k < fb.size(); ++k) {
    const bool stepped = secondsOf(s, fb[k].time) >= 10.0;
    EXPECT_LT((fb[k].gyro - hb[k].gyro - (stepped ? gyroBoard : Eigen::Vector3d::Zero())).norm(), 1e-15) << k;
    EXPECT_LT((fb[k].accel - hb[k].accel - (stepped ? accelBoard : Eigen::Vector3d::Zero())).norm(), 1e-13) << k;
  }
  EXPECT_EQ(faulty.bias.at(0).size(), healthy.bias.at(0).size());
  EXPECT_EQ((faulty.bias.at(0).back().gyro - healthy.bias.at(0).back().gyro).norm(), 0.0);
}

TEST(ImuFaults, SameSeedSameFaultyOutput) {
  const std::string fault = "    - {imu: 4, start_s: 6, type: bias_step, gyro_dph: [0, 0, 500]}\n";
  const SimRun a = simulate(fault), b = simulate(fault);
  for (const auto& [id, rows] : a.rows)
    for (std::size_t k = 0; k < rows.size(); ++k) ASSERT_EQ(rows[k].sample.gyroCounts, b.rows.at(id)[k].sample.gyroCounts);
  for (const auto& [id, rows] : a.bias)
    for (std::size_t k = 0; k < rows.size(); ++k) ASSERT_EQ(rows[k].gyro, b.bias.at(id)[k].gyro);
}

}  // namespace
}  // namespace slipguard::sim
