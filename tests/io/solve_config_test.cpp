// The solve configuration: defaults, relative paths, and each kind of bad input named with its
// file, line and key.
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/solve_config.h"
#include "test_support.h"

#include <filesystem>

namespace slipguard::io {
namespace {

std::string setup(const std::string& body) {
  const std::string dir = test::scratchDir();
  for (const char* f : {"rover.obs", "base.obs", "brdc.nav", "imu.csv", "cluster.yaml"}) test::writeFile(dir + "/" + f, "x");
  test::writeFile(dir + "/solve.yaml", body);
  return dir;
}

std::string errorOf(const std::string& body) {
  const std::string dir = setup(body);
  try {
    readSolveConfig(dir + "/solve.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SolveConfig, DefaultsAndRelativePaths) {
  const std::string dir = setup("rover: rover.obs\nbase: base.obs\nnav: brdc.nav\nbase_position: header\n");
  const SolveConfig c = readSolveConfig(dir + "/solve.yaml");
  EXPECT_EQ(std::filesystem::path(c.rover), std::filesystem::path(dir) / "rover.obs");
  ASSERT_EQ(c.nav.size(), 1u);
  EXPECT_EQ(c.mode, "batch");
  EXPECT_EQ(c.frequencies, 2);
  EXPECT_EQ(c.systems, "GECJ");
  EXPECT_DOUBLE_EQ(c.elevationMaskDeg, 15.0);
  EXPECT_FALSE(c.basePositionEcef.has_value());
  EXPECT_TRUE(c.basePositionFromHeader);
  EXPECT_EQ(std::filesystem::path(c.outputDir), std::filesystem::path(dir) / "out");
}

// ionosphere / troposphere (graph/atmosphere_model.h): auto by default, the listed words, and a
// wrong word named with its line.
TEST(SolveConfig, AtmosphereKeys) {
  const std::string base = "rover: rover.obs\nbase: base.obs\nnav: brdc.nav\nbase_position: header\n";
  const SolveConfig defaults = readSolveConfig(setup(base) + "/solve.yaml");
  EXPECT_EQ(defaults.ionosphere, "auto");
  EXPECT_EQ(defaults.troposphere, "auto");
  const SolveConfig c = readSolveConfig(setup(base + "ionosphere: float\ntroposphere: estimate\n") + "/solve.yaml");
  EXPECT_EQ(c.ionosphere, "float");
  EXPECT_EQ(c.troposphere, "estimate");
  const std::string iono = errorOf(base + "ionosphere: maybe\n");
  EXPECT_NE(iono.find("'ionosphere': expected auto, off, weighted or float, got 'maybe'"), std::string::npos) << iono;
  EXPECT_NE(iono.find("solve.yaml:5"), std::string::npos) << iono;
  EXPECT_NE(errorOf(base + "troposphere: saas\n").find("'troposphere': expected auto, model or estimate"), std::string::npos);
}

// The base position is explicit: coordinates, or `base_position: header` for the base file's
// APPROX POSITION XYZ; nothing given is an error that says what to write.
TEST(SolveConfig, BasePositionMustBeGiven) {
  const std::string files = "rover: rover.obs\nbase: base.obs\nnav: brdc.nav\n";
  const std::string none = errorOf(files);
  EXPECT_NE(none.find("the base position is not given"), std::string::npos) << none;
  EXPECT_NE(none.find("base_position: header"), std::string::npos) << none;
  EXPECT_NE(none.find("solve.yaml"), std::string::npos) << none;
  EXPECT_NE(errorOf(files + "base_position: approx\n").find("the only value is 'header'"), std::string::npos);
  EXPECT_NE(errorOf(files + "base_position: header\nbase_position_ecef: [-3817681.1, 3562839.4, 3650159.2]\n").find("not several"),
            std::string::npos);
  const std::string dir = setup(files + "base_position_ecef: [-3817681.1, 3562839.4, 3650159.2]\n");
  const SolveConfig c = readSolveConfig(dir + "/solve.yaml");
  ASSERT_TRUE(c.basePositionEcef.has_value());
  EXPECT_FALSE(c.basePositionFromHeader);
}

TEST(SolveConfig, AllKeys) {
  const std::string dir = setup(
      "rover: rover.obs\nbase: base.obs\nnav: [brdc.nav, brdc.nav]\nbase_position_llh: [35.0, 137.0, 100.0]\n"
      "systems: [G, E]\nfrequencies: 1\nelevation_mask_deg: 10\nmode: window\nwindow_s: 20\noutput_dir: o\n"
      "motion_q_horizontal: 2\nmotion_q_vertical: 0.5\nratio_threshold: 2.5\nmin_success_rate: 0.99\n"
      "min_fixed_ambiguities: 5\nmin_fixed_per_epoch: 3\nmax_gap_s: 4\n");
  const SolveConfig c = readSolveConfig(dir + "/solve.yaml");
  EXPECT_EQ(c.nav.size(), 2u);
  ASSERT_TRUE(c.basePositionEcef.has_value());
  const Geodetic g = ecefToGeodetic(*c.basePositionEcef);
  EXPECT_NEAR(g.h, 100.0, 1e-6);
  EXPECT_EQ(c.systems, "GE");
  EXPECT_EQ(c.frequencies, 1);
  EXPECT_EQ(c.mode, "window");
  EXPECT_DOUBLE_EQ(c.windowSeconds, 20.0);
  EXPECT_DOUBLE_EQ(c.motionQHorizontal, 2.0);
  EXPECT_DOUBLE_EQ(c.ratioThreshold, 2.5);
  EXPECT_EQ(c.minFixedAmbiguities, 5);
  EXPECT_EQ(c.minFixedPerEpoch, 3);
  EXPECT_DOUBLE_EQ(c.maxGapSeconds, 4.0);
}

TEST(SolveConfig, ImuKeys) {
  const std::string dir = setup("rover: rover.obs\nbase: base.obs\nnav: brdc.nav\nbase_position: header\n");
  test::writeFile(dir + "/imu.csv", "gpst,imu,gx,gy,gz,ax,ay,az\n");
  test::writeFile(dir + "/cluster.yaml", "imus: []\n");
  test::writeFile(dir + "/noise.yaml", "rate_hz: 100\n");
  test::writeFile(dir + "/solve.yaml", "rover: rover.obs\nbase: base.obs\nnav: brdc.nav\nbase_position: header\nimu: imu.csv\ncluster: cluster.yaml\n"
                                 "imu_select: [0, 2]\nimu_noise: noise.yaml\nmax_imu_bridge_s: 12\n");
  const SolveConfig c = readSolveConfig(dir + "/solve.yaml");
  EXPECT_EQ(c.imu, dir + "/imu.csv");
  EXPECT_EQ(c.cluster, dir + "/cluster.yaml");
  EXPECT_EQ(c.imuNoise, dir + "/noise.yaml");
  EXPECT_EQ(c.imuSelect, (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(c.maxImuBridgeSeconds, 12.0);
  test::writeFile(dir + "/solve.yaml", "rover: rover.obs\nbase: base.obs\nnav: brdc.nav\nbase_position: header\ncluster: cluster.yaml\n");
  EXPECT_THROW(readSolveConfig(dir + "/solve.yaml"), Error);
  test::writeFile(dir + "/solve.yaml", "rover: rover.obs\nbase: base.obs\nnav: brdc.nav\nbase_position: header\nmax_imu_bridge_s: -1\n");
  EXPECT_THROW(readSolveConfig(dir + "/solve.yaml"), Error);
}

// Antennas: antex relative to the config and existing; the overrides need it and a non-blank name.
TEST(SolveConfig, AntennaKeys) {
  const std::string files = "rover: rover.obs\nbase: base.obs\nnav: brdc.nav\nbase_position: header\n";
  const std::string dir = setup(files + "antex: brdc.nav\nrover_antenna: \"JAVRINGANT_DM   NONE\"\nbase_antenna: TRM59800.00\n");
  const SolveConfig c = readSolveConfig(dir + "/solve.yaml");
  EXPECT_EQ(std::filesystem::path(c.antex), std::filesystem::path(dir) / "brdc.nav");
  EXPECT_EQ(c.roverAntenna, "JAVRINGANT_DM   NONE");
  EXPECT_EQ(c.baseAntenna, "TRM59800.00");
  const SolveConfig none = readSolveConfig(setup(files) + "/solve.yaml");
  EXPECT_TRUE(none.antex.empty());
  EXPECT_TRUE(none.roverAntenna.empty());
  EXPECT_NE(errorOf(files + "antex: igs.atx\n").find("file not found"), std::string::npos);
  EXPECT_NE(errorOf(files + "rover_antenna: LEIAR25\n").find("need an antex"), std::string::npos);
  const std::string blank = errorOf(files + "antex: brdc.nav\nbase_antenna: \"  \"\n");
  EXPECT_NE(blank.find("'base_antenna'"), std::string::npos) << blank;
  EXPECT_NE(blank.find("solve.yaml:6"), std::string::npos) << blank;
}

TEST(SolveConfig, BadInputNamesFileLineAndKey) {
  const std::string base = "rover: rover.obs\nbase: base.obs\nnav: brdc.nav\n";
  const std::string withBase = base + "base_position: header\n";
  EXPECT_NE(errorOf(withBase + "elevation_msk: 10\n").find("unknown key 'elevation_msk'"), std::string::npos);
  EXPECT_NE(errorOf(withBase + "elevation_msk: 10\n").find("solve.yaml:5"), std::string::npos);
  EXPECT_NE(errorOf("rover: missing.obs\nbase: base.obs\nnav: brdc.nav\n").find("file not found"), std::string::npos);
  EXPECT_NE(errorOf("rover: rover.obs\nnav: brdc.nav\n").find("'base'"), std::string::npos);
  EXPECT_NE(errorOf(withBase + "frequencies: 4\n").find("'frequencies': must be in 1..3"), std::string::npos);
  EXPECT_NE(errorOf(withBase + "systems: [G, X]\n").find("unknown system 'X'"), std::string::npos);
  EXPECT_NE(errorOf(withBase + "mode: online\n").find("'mode'"), std::string::npos);
  EXPECT_NE(errorOf(base + "base_position_ecef: [1, 2, 3]\n").find("not on the Earth"), std::string::npos);
  EXPECT_NE(errorOf(base + "base_position_ecef: [1, 2]\n").find("list of 3 numbers"), std::string::npos);
  EXPECT_NE(errorOf(withBase + "carrier_sigma_m: -1\n").find("must be positive"), std::string::npos);
  EXPECT_NE(errorOf(withBase + "min_success_rate: 1\n").find("below 1"), std::string::npos);
  EXPECT_NE(errorOf("rover: [oops\n").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(errorOf("- a\n- b\n").find("expected a YAML map"), std::string::npos);
}

// The chunked batch's keys: defaults, and an overlap that would never let the chunks advance.
TEST(SolveConfig, ChunkKeys) {
  const std::string withBase = "rover: rover.obs\nbase: base.obs\nnav: brdc.nav\nbase_position: header\n";
  const SolveConfig d = readSolveConfig(setup(withBase) + "/solve.yaml");
  EXPECT_DOUBLE_EQ(d.chunkSeconds, 0.0);     // left out: 1800 epochs (graph/chunked_run.h)
  EXPECT_DOUBLE_EQ(d.overlapSeconds, -1.0);  // left out: a sixth of the chunk
  const SolveConfig c = readSolveConfig(setup(withBase + "chunk_s: 300\noverlap_s: 60\n") + "/solve.yaml");
  EXPECT_DOUBLE_EQ(c.chunkSeconds, 300.0);
  EXPECT_DOUBLE_EQ(c.overlapSeconds, 60.0);
  EXPECT_NE(errorOf(withBase + "chunk_s: 0\n").find("'chunk_s': must be positive"), std::string::npos);
  EXPECT_NE(errorOf(withBase + "chunk_s: -60\n").find("'chunk_s': must be positive"), std::string::npos);
  EXPECT_NE(errorOf(withBase + "overlap_s: -1\n").find("'overlap_s': must be 0 or more"), std::string::npos);
  const std::string e = errorOf(withBase + "chunk_s: 300\noverlap_s: 300\n");
  EXPECT_NE(e.find("'overlap_s' (300"), std::string::npos) << e;
  EXPECT_NE(e.find("shorter than 'chunk_s'"), std::string::npos) << e;
  EXPECT_NE(e.find("solve.yaml:6"), std::string::npos) << e;
  EXPECT_EQ(errorOf(withBase + "chunk_s: 200\n"), "");  // its overlap: a sixth of it
}

}  // namespace
}  // namespace slipguard::io

namespace slipguard::io {
namespace {

// data/solve_example.yaml documents every key: it must parse, with the demo's files beside it.
TEST(SolveConfig, TheDocumentedExampleParses) {
  const std::string dir = test::scratchDir();
  std::filesystem::create_directories(dir + "/data");
  std::filesystem::create_directories(dir + "/demo_out/sim");
  for (const char* f : {"rover.obs", "base.obs", "brdc.nav", "imu.csv", "cluster.yaml"}) test::writeFile(dir + "/demo_out/sim/" + f, "x");
  std::filesystem::copy_file(test::sourceDir() + "/data/solve_example.yaml", dir + "/data/solve_example.yaml");
  const SolveConfig c = readSolveConfig(dir + "/data/solve_example.yaml");
  EXPECT_EQ(c.systems, "GECJ");
  EXPECT_EQ(c.frequencies, 2);
  EXPECT_EQ(c.maxIterations, 200);
  EXPECT_DOUBLE_EQ(c.maxFixedSigmaM, 0.05);
  EXPECT_EQ(std::filesystem::path(c.outputDir).filename(), "solve");
  EXPECT_EQ(std::filesystem::path(c.imu).filename(), "imu.csv");  // the demo's cluster run
  EXPECT_EQ(std::filesystem::path(c.cluster).filename(), "cluster.yaml");
  EXPECT_EQ(c.imuSelect, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_TRUE(c.imuNoise.empty());  // measured on the log's static start
}

}  // namespace
}  // namespace slipguard::io
