// `slipguard evaluate --ambiguities`: the fixed DDs of real solves checked at integer level,
// batch and window, against the simulator's true integers (ambiguities_truth.csv) and, on real
// static data, against the integers the known positions give (--ambiguities-truth-from).
// The counts asserted are the ones measured (README "Integer-level evaluation").
#include "test_support.h"

#include <regex>

using namespace slipguard;

namespace {

using test::jsonNumber;

struct IntegerCounts {
  double fixed, right, wrong, unknown;
};

IntegerCounts countsOf(const std::string& json) {
  return {jsonNumber(json, "fixed_dd"), jsonNumber(json, "right"), jsonNumber(json, "wrong"), jsonNumber(json, "unknown")};
}

// Solves `yaml` (mode and output_dir appended) and returns the output folder.
std::string solve(const std::string& dir, const std::string& name, const std::string& yaml, const std::string& mode) {
  const std::string out = dir + "/" + name + "_" + mode;
  test::writeFile(out + ".yaml", yaml + "mode: " + mode + "\noutput_dir: " + out + "\n");
  std::string log;
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " --quiet solve " + out + ".yaml", &log), 0) << log;
  return out;
}

std::string evaluate(const std::string& arguments) {
  std::string out;
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " evaluate " + arguments, &out), 0) << out;
  std::cout << out;
  return out;
}

}  // namespace

// The demo drive (data/sim_drive.yaml): 41 slip events, overpasses and a tunnel. Measured: every
// fixed DD right, batch and window, with the cluster and GNSS-only. Before the window wrote its
// held integers (graph/window_run.cpp), 128 of its 192 with the cluster were 1-2 cycles off.
TEST(EvaluateAmbiguities, EveryFixedDdOfTheDemoDriveIsTheTrueInteger) {
  const std::string dir = test::scratchDir();
  std::string log;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " --quiet simulate " + test::sourceDir() + "/data/sim_drive.yaml -o " +
                                 dir + "/sim",
                             &log),
            0)
      << log;
  const std::string sim = dir + "/sim";
  const std::string gnss = "rover: " + sim + "/rover.obs\nbase: " + sim + "/base.obs\nnav: [" + sim + "/brdc.nav]\nbase_position: header\n";
  const std::string imu = gnss + "imu: " + sim + "/imu.csv\ncluster: " + sim + "/cluster.yaml\n";
  struct Run {
    std::string name, yaml, mode;
    IntegerCounts expected;
  };
  const std::vector<Run> runs = {{"cluster", imu, "batch", {48, 48, 0, 0}},
                                 {"cluster", imu, "window", {192, 192, 0, 0}},
                                 {"gnss", gnss, "batch", {90, 90, 0, 0}},
                                 {"gnss", gnss, "window", {192, 192, 0, 0}}};
  for (const Run& r : runs) {
    const std::string out = solve(dir, r.name, r.yaml, r.mode);
    const std::string json = evaluate("--solution " + out + "/solution.pos --truth " + sim + "/truth.csv --slips " + out +
                                      "/slips.csv --slips-truth " + sim + "/slips_truth.csv --ambiguities " + out +
                                      "/ambiguities.csv --ambiguities-truth " + sim + "/ambiguities_truth.csv");
    const IntegerCounts c = countsOf(json);
    EXPECT_EQ(c.fixed, r.expected.fixed) << r.name << " " << r.mode;
    EXPECT_EQ(c.right, r.expected.right) << r.name << " " << r.mode;
    EXPECT_EQ(c.wrong, 0) << r.name << " " << r.mode;
    EXPECT_EQ(c.unknown, 0) << r.name << " " << r.mode;
    // Slips: every alarm that was no slip counts, here all of them rejected (a pre-screen's flag
    // on the band of a satellite that did not slip, cleared by the jump test). Measured 26.
    EXPECT_EQ(jsonNumber(json, "false_alarms"), 26) << r.name << " " << r.mode;
    EXPECT_EQ(jsonNumber(json, "new_arc"), 0) << r.name << " " << r.mode;
  }
}

// Real static data: the truth from the surveyed points (0.99 m, 5.3 km and 3.3 km baselines).
// Unknown: DDs whose carrier-minus-range median is 0.1 cycle or more from an integer, or whose
// two arcs share no epoch before a slip decision (window arcs against an earlier class root).
TEST(EvaluateAmbiguities, RealStaticDataFromKnownPositions) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  SLIPGUARD_REQUIRE_SHARED(geonet, "geonet_0759_3040");
  SLIPGUARD_REQUIRE_SHARED(cssrlib, "cssrlib_078");
  const std::string dir = test::scratchDir();
  struct Data {
    std::string name, yaml, files, points;
    IntegerCounts batch, window;
    double batchFloatErrorRms;  // the fixed DDs' float - true integer in their sigmas (1 if calibrated)
  };
  const std::vector<Data> sets = {
      {"nagoya",
       "rover: " + nagoya + "/rover.obs\nbase: " + nagoya + "/base.obs\nnav: [" + nagoya +
           "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\nsystems: [G, E, C, J]\nfrequencies: 2\n",
       nagoya + "/rover.obs " + nagoya + "/base.obs " + nagoya + "/base.nav",
       "--truth-llh 35.13469901 136.97757549 104.8626 --base-ecef -3817681.1213 3562839.4311 3650159.1593",
       {52, 52, 0, 0},
       {53, 53, 0, 0},
       2.762},
      {"geonet",
       "rover: " + geonet + "/07590920.05o\nbase: " + geonet + "/30400920.05o\nnav: [" + geonet +
           "/07590920.05n]\nbase_position_ecef: [-3978242.4348, 3382841.1715, 3649902.7667]\nsystems: [G]\n"
           "elevation_mask_deg: 10\n",
       geonet + "/07590920.05o " + geonet + "/30400920.05o " + geonet + "/07590920.05n",
       "--truth-ecef -3976219.6636 3382372.5411 3652513.0541 --base-ecef -3978242.4348 3382841.1715 3649902.7667",
       {16, 12, 0, 4},
       {21, 12, 0, 9},
       0.684},
      {"cssrlib",
       "rover: " + cssrlib + "/SEPT078M1.21O\nbase: " + cssrlib + "/3034078M1.21O\nnav: [" + cssrlib +
           "/SEPT078M.21P]\nbase_position_ecef: [-3959400.631, 3385704.533, 3667523.111]\nsystems: [G, E, C, J]\n"
           "frequencies: 2\n",
       cssrlib + "/SEPT078M1.21O " + cssrlib + "/3034078M1.21O " + cssrlib + "/SEPT078M.21P",
       "--truth-ecef -3962108.673 3381309.574 3668678.638 --base-ecef -3959400.631 3385704.533 3667523.111",
       {65, 59, 0, 6},
       {78, 33, 0, 45},
       2.241}};
  for (const Data& d : sets) {
    for (const std::string mode : {"batch", "window"}) {
      const std::string out = solve(dir, d.name, d.yaml, mode);
      const std::string json = evaluate("--solution " + out + "/solution.pos " + d.points + " --ambiguities " + out +
                                        "/ambiguities.csv --ambiguities-truth-from " + d.files);
      const IntegerCounts c = countsOf(json);
      // The batch's covariance is too optimistic on the real data (multipath correlated over
      // minutes; the integrity issue's first item, not done): measured 2.76 nagoya, 2.24 cssrlib.
      if (mode == std::string("batch")) {
        EXPECT_NEAR(jsonNumber(json, "float_error_normalized_rms"), d.batchFloatErrorRms, 0.05) << d.name;
      }
      const IntegerCounts& e = mode == "batch" ? d.batch : d.window;
      EXPECT_EQ(c.fixed, e.fixed) << d.name << " " << mode;
      EXPECT_EQ(c.right, e.right) << d.name << " " << mode;
      EXPECT_EQ(c.wrong, 0) << d.name << " " << mode;
      EXPECT_EQ(c.unknown, e.unknown) << d.name << " " << mode;
    }
  }
}

TEST(EvaluateAmbiguities, BadInputSaysWhatIsMissing) {
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/sol.pos", "% test\n");
  test::writeFile(dir + "/amb.csv", "arc,sat\n");
  test::writeFile(dir + "/truth.csv", "gpst,receiver,sat,signal,integer\n");
  std::string out;
  // A truth file without the scored file, and the known-position truth without the base point.
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " evaluate --solution " + dir + "/sol.pos --truth-llh 1 2 3 " +
                                 "--ambiguities-truth " + dir + "/truth.csv",
                             &out),
            1);
  EXPECT_NE(out.find("--ambiguities"), std::string::npos) << out;
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " evaluate --solution " + dir + "/sol.pos --truth-llh 1 2 3 " +
                                 "--ambiguities " + dir + "/amb.csv --ambiguities-truth-from " + dir + "/sol.pos " + dir +
                                 "/sol.pos " + dir + "/sol.pos",
                             &out),
            1);
  EXPECT_NE(out.find("--base-ecef"), std::string::npos) << out;
  // --ambiguities alone: no truth to score it against.
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " evaluate --solution " + dir + "/sol.pos --truth-llh 1 2 3 " +
                                 "--ambiguities " + dir + "/amb.csv",
                             &out),
            1);
  EXPECT_NE(out.find("--ambiguities-truth"), std::string::npos) << out;
}
