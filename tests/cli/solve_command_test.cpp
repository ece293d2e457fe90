// `slipguard solve` end to end through the binary: outputs and summary on success; exit code 1,
// the file named and nothing written on bad input.
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

using namespace slipguard;

TEST(SolveCommand, WritesAllOutputs) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string out = test::scratchDir();
  test::writeFile(out + "/solve.yaml", "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                           "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\n"
                                           "systems: [G]\nfrequencies: 1\n");
  std::string log;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/solve.yaml --out " + out + "/o", &log), 0) << log;
  EXPECT_NE(log.find("301 epochs: 301 fixed (100.0 %)"), std::string::npos) << log;
  for (const char* f : {"solution.pos", "states.csv", "residuals.csv", "ambiguities.csv", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(out + "/o/" + f)) << f;
  const std::string residuals = test::readFile(out + "/o/residuals.csv");
  EXPECT_EQ(residuals.rfind("gpst,factor,sat,ref_sat,signal,residual,sigma,normalized,robust_weight,arc\n", 0), 0u);
  EXPECT_NE(residuals.find(",carrier,G"), std::string::npos);
  EXPECT_NE(test::readFile(out + "/o/summary.json").find("\"fix_rate\": 1"), std::string::npos);
}

TEST(SolveCommand, BadConfigExitsOneAndWritesNothing) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string out = test::scratchDir();
  test::writeFile(out + "/solve.yaml", "rover: " + dir + "/rover.obs\nbase: " + dir + "/nope.obs\nnav: " + dir +
                                           "/base.nav\noutput_dir: o\n");
  std::string log;
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/solve.yaml", &log), 1) << log;
  EXPECT_NE(log.find("nope.obs"), std::string::npos) << log;
  EXPECT_NE(log.find("solve.yaml"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(out + "/o"));
}

// The base position is checked against the base's own single-point solution: 100 m off (a
// wrong datum or antenna height) stops with both positions named, exit 1 and nothing written;
// `base_position: header` takes the file's APPROX POSITION XYZ and says so in summary.json.
TEST(SolveCommand, BasePositionOffStopsAndHeaderIsReported) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string out = test::scratchDir();
  const std::string files = "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                            "/base.nav]\nsystems: [G]\nfrequencies: 1\n";
  // 0.0009 deg of latitude: 100 m north of the surveyed point.
  test::writeFile(out + "/off.yaml", files + "base_position_llh: [35.135607705, 136.977577939, 104.853]\noutput_dir: off\n");
  std::string log;
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/off.yaml", &log), 1) << log;
  EXPECT_NE(log.find("off.yaml"), std::string::npos) << log;
  EXPECT_NE(log.find("lat 35.1356077"), std::string::npos) << log;             // the position given
  EXPECT_NE(log.find("single-point solution over its first 10 epochs"), std::string::npos) << log;
  EXPECT_NE(log.find("lat 35.1347"), std::string::npos) << log;                // the base's own (3.7 m off the point)
  EXPECT_NE(log.find("is 96.9 m from"), std::string::npos) << log;             // measured
  EXPECT_FALSE(std::filesystem::exists(out + "/off"));

  test::writeFile(out + "/header.yaml", files + "base_position: header\noutput_dir: header\n");
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/header.yaml", &log), 0) << log;
  const std::string summary = test::readFile(out + "/header/summary.json");
  EXPECT_NE(summary.find("\"source\": \"header\""), std::string::npos) << summary;
  const double offset = test::jsonNumber(summary, "spp_offset_m");
  std::cout << "nagoya base: header position " << offset << " m from the base's own SPP\n";
  EXPECT_LT(offset, 10.0);

  test::writeFile(out + "/given.yaml", files + "base_position_llh: [35.134707705, 136.977577939, 104.853]\noutput_dir: given\n");
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/given.yaml", &log), 0) << log;
  EXPECT_NE(test::readFile(out + "/given/summary.json").find("\"source\": \"config\""), std::string::npos);
}

// With an IMU: --imu-select picks one IMU (states.csv gains attitude and biases, summary.json an
// imu block); --no-imu solves GNSS-only from the same config; both together are refused.
TEST(SolveCommand, ImuSelectAndNoImu) {
  const std::string out = test::scratchDir();
  std::string scenario = test::readFile(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive.yaml");
  scenario.replace(scenario.find("duration_s: 300"), 15, "duration_s: 60");
  test::writeFile(out + "/drive.yaml", scenario);
  std::string log;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " simulate " + out + "/drive.yaml -o " + out + "/sim", &log), 0) << log;
  const std::string sim = out + "/sim";
  test::writeFile(out + "/solve.yaml", "rover: " + sim + "/rover.obs\nbase: " + sim + "/base.obs\nnav: " + sim +
                                           "/brdc.nav\nbase_position: header\nimu: " + sim + "/imu.csv\ncluster: " + sim +
                                           "/cluster.yaml\nsystems: [G, E, C]\n");
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/solve.yaml --imu-select 0 --out " + out + "/one",
                             &log),
            0)
      << log;
  EXPECT_NE(test::readFile(out + "/one/states.csv").find(",qw,qx,qy,qz,roll_deg,pitch_deg,heading_deg,bgx"),
            std::string::npos);
  EXPECT_NE(test::readFile(out + "/one/summary.json").find("\"imus_fused\": \"0\""), std::string::npos);
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/solve.yaml --no-imu --out " + out + "/none", &log),
            0)
      << log;
  EXPECT_EQ(test::readFile(out + "/none/states.csv").find(",qw"), std::string::npos);
  EXPECT_EQ(test::readFile(out + "/none/summary.json").find("\"imu\""), std::string::npos);
  EXPECT_NE(test::runCommand(test::slipguardBinary() + " solve " + out + "/solve.yaml --no-imu --imu-select 0", &log), 0);
  EXPECT_NE(log.find("excludes"), std::string::npos) << log;
}
