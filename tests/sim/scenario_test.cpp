// Scenario YAML: defaults, segment expansion, and clear errors (file, line, key) on bad input.
#include "test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/sim/scenario.h"

#include <gtest/gtest.h>

namespace slipguard::sim {
namespace {

const char* kMinimal = R"(
start_time: "2024-06-24 08:25:00"
duration_s: 20
base_llh_deg: [35.0, 137.0, 50.0]
)";

std::string errorOf(const std::string& text) {
  try {
    parseScenario(text, "bad.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, MinimalScenarioTakesDefaults) {
  const Scenario s = parseScenario(kMinimal, "min.yaml");
  EXPECT_EQ(s.start, GpsTime::fromCalendar(2024, 6, 24, 8, 25, 0.0));
  EXPECT_DOUBLE_EQ(s.duration_s, 20.0);
  ASSERT_EQ(s.board.imus.size(), 4u);  // the draft's board: 4 x MPU6050 on a 10 mm square
  EXPECT_NEAR(s.board.imus[0].position_m.x(), 0.005, 1e-12);
  EXPECT_NEAR(s.board.imus[0].position_m.y(), 0.005, 1e-12);
  EXPECT_NEAR(s.board.imus[2].position_m.x(), -0.005, 1e-12);
  EXPECT_EQ(s.board.imus[1].spec.model, "MPU6050");
  EXPECT_TRUE(s.simulate_gnss);
  EXPECT_EQ(s.gnss.bands.at('G'), (std::vector<std::string>{"L1C", "L2W"}));
  EXPECT_EQ(s.gnss.bands.at('C'), (std::vector<std::string>{"L2I", "L6I"}));
  EXPECT_TRUE(s.segments.empty());
}

TEST(Scenario, SegmentsOutagesAndSlipsAreParsed) {
  const std::string text = std::string(kMinimal) + R"(
trajectory:
  - {type: straight, duration_s: 5, speed_mps: 4}
  - {type: turn, duration_s: 4, angle_deg: -45}
  - {type: figure_eight, duration_s: 10}
  - {type: stop, duration_s: 1}
outages:
  - {start_s: 3, duration_s: 2}
  - {start_s: 5, duration_s: 4, below_elevation_deg: 30, azimuth_deg: [300, 40]}
slips:
  listed: [{time_s: 7, sat: G07, signal: L2W, cycles: -4, lli: true}]
  random: {count: 3, max_cycles: 2}
)";
  const Scenario s = parseScenario(text, "ok.yaml");
  ASSERT_EQ(s.segments.size(), 5u);  // figure-eight = two turns
  EXPECT_EQ(s.segments[1].kind, TrajectorySegment::Kind::Turn);
  EXPECT_NEAR(s.segments[1].turn_angle_rad, -constants::kPi / 4, 1e-12);
  EXPECT_NEAR(s.segments[2].turn_angle_rad, 2 * constants::kPi, 1e-12);
  EXPECT_NEAR(s.segments[3].turn_angle_rad, -2 * constants::kPi, 1e-12);
  EXPECT_DOUBLE_EQ(s.segments[2].speed_mps, 4.0);
  ASSERT_EQ(s.outages.size(), 2u);
  EXPECT_TRUE(s.outages[0].all);
  EXPECT_FALSE(s.outages[1].all);
  EXPECT_NEAR(s.outages[1].azimuth_from_rad, 300 * constants::kDegToRad, 1e-12);
  ASSERT_EQ(s.listed_slips.size(), 1u);
  EXPECT_EQ(s.listed_slips[0].cycles, -4);
  EXPECT_TRUE(s.listed_slips[0].lli);
  EXPECT_EQ(s.random_slips.count, 3);
  EXPECT_DOUBLE_EQ(s.random_slips.end_s, 20.0);
}

TEST(Scenario, BadInputNamesFileLineAndKey) {
  EXPECT_NE(errorOf(std::string(kMinimal) + "durration_s: 3\n").find("bad.yaml:5: scenario: unknown key 'durration_s'"), std::string::npos)
      << errorOf(std::string(kMinimal) + "durration_s: 3\n");
  EXPECT_NE(errorOf(std::string(kMinimal) + "trajectory:\n  - {type: jump, duration_s: 3}\n").find("unknown segment type 'jump'"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "trajectory:\n  - {type: segment, duration_s: 3, yaw_rate_dps: 5}\n  - {type: turn, duration_s: 3, angle_deg: 9}\n")
                .find("must follow one that ends at zero heading rate"),
            std::string::npos);
  EXPECT_NE(errorOf("start_time: \"2024-13-01 00:00:00\"\nduration_s: 3\nbase_llh_deg: [35, 137, 0]\n").find("bad.yaml:1: start_time"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "board: {imus: [{id: 0, model: LSM6, position_m: [0, 0, 0]}]}\n").find("unknown IMU model 'LSM6'"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "board: {imus: [{id: 0, position_m: [0, 0, 0], R_board_sensor: [[1,0,0],[0,1,0],[0,0,2]]}]}\n")
                .find("not a rotation"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "board: {rate_hz: 7}\n").find("whole microseconds"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "slips: {listed: [{time_s: 1, sat: G01, signal: C1C, cycles: 1}]}\n").find("carrier code"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "slips: {listed: [{time_s: 1, sat: G01, signal: L1C, cycles: 1.5}]}\n").find("non-zero integer"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "gnss: {systems: [R]}\n").find("expected G, E or C"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "gnss: {signals: {G: [L1C, L7Q]}}\n").find("G has no carrier L7Q"), std::string::npos);
  EXPECT_NE(errorOf("duration_s: [").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(errorOf("duration_s: 3\nbase_llh_deg: [35, 137, 0]\n").find("start_time"), std::string::npos);
  EXPECT_THROW(loadScenario("/nonexistent/scenario.yaml"), Error);
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const char* name :
       {"/data/sim_drive.yaml", "/data/sim_static.yaml", "/data/sim_imu_fault.yaml", "/data/sim_imu_stuck.yaml"}) {
    const Scenario s = loadScenario(slipguard::test::sourceDir() + name);
    EXPECT_GT(s.duration_s, 0.0) << name;
    EXPECT_EQ(s.board.imus.size(), 4u) << name;
  }
}

}  // namespace
}  // namespace slipguard::sim
