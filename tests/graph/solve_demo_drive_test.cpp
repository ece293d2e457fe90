// The demo's own drive (data/sim_drive.yaml through `slipguard simulate`), solved with the
// documented example config as tools/demo.sh does: with the 4-IMU cluster, with IMU 0 alone and
// GNSS-only, beside RTKLIB forward and combined with data/rtklib_rtk.conf. The README's demo rows.
#include "solve_test_support.h"

#include "slipguard/io/truth_file.h"

#include <iostream>

namespace slipguard::test {
namespace {

struct DemoRun {
  io::AccuracyScore score;
  graph::SolveRunReport report;
  io::SlipScore slips;
};

DemoRun solveDemo(io::SolveConfig config, const std::string& out, const std::vector<io::TruthRecord>& truth,
                  const std::string& name) {
  config.outputDir = out;
  WarningLog warnings;
  warnings.setSink(nullptr);
  DemoRun r;
  r.report = graph::runSolve(config, warnings);
  r.score = scoreAgainstTruth(solutionOf(config), truth);
  r.slips = slipScoreOf(config, std::filesystem::path(config.rover).parent_path().string() + "/slips_truth.csv", config.rover);
  std::cout << "demo drive, " << name << ": " << r.score.epochs << " epochs, fix " << 100.0 * r.score.fixRate
            << " %, wrong " << 100.0 * r.score.wrongFixRate << " %, h rms " << r.score.horizontalRms * 1e3
            << " mm, v rms " << r.score.verticalRms * 1e3 << " mm; " << r.report.fixedAmbiguities << " of "
            << r.report.ddAmbiguities << " DD ambiguities fixed; slips " << describe(r.slips) << "\n";
  return r;
}

TEST(SolveDemoDrive, SmootherWithAndWithoutImuFixesWhereRtklibDoesNot) {
  const std::string dir = scratchDir();
  std::string log;
  ASSERT_EQ(runCommand(slipguardBinary() + " --quiet simulate " + sourceDir() + "/data/sim_drive.yaml -o " + dir +
                           "/demo_out/sim",
                       &log),
            0)
      << log;
  std::filesystem::create_directories(dir + "/data");
  std::filesystem::copy_file(sourceDir() + "/data/solve_example.yaml", dir + "/data/solve_example.yaml");
  const io::SolveConfig config = io::readSolveConfig(dir + "/data/solve_example.yaml");
  ASSERT_FALSE(config.imu.empty()) << "the example config is the demo's cluster run";
  const auto truth = io::readTruthCsv(dir + "/demo_out/sim/truth.csv");

  const DemoRun cluster = solveDemo(config, dir + "/solve", truth, "4-IMU cluster");
  io::SolveConfig single = config;
  single.imuSelect = {0};  // --imu-select 0
  const DemoRun one = solveDemo(single, dir + "/solve_imu0", truth, "IMU 0 alone");
  io::SolveConfig gnssOnly = config;
  gnssOnly.imu.clear(), gnssOnly.cluster.clear();  // --no-imu
  const DemoRun gnss = solveDemo(gnssOnly, dir + "/solve_gnss", truth, "GNSS-only");
  io::SolveConfig windowMode = config;
  windowMode.mode = "window";  // --mode window: the near-real-time head solution
  const DemoRun window = solveDemo(windowMode, dir + "/solve_window", truth, "window, 4-IMU cluster");

  // Measured (the README's demo table): 289 epochs each (none in the 8 s tunnel and the two
  // overpasses), every one fixed, no wrong fix; horizontal / vertical RMS cluster 2.5 / 2.5 mm,
  // IMU 0 2.4 / 2.8 mm, GNSS-only 2.5 / 3.9 mm; 168 of 168 DD ambiguities fixed by the cluster run.
  // The IMU changes the vertical only here: the GNSS-only smoother already fixes every epoch.
  for (const DemoRun* r : {&cluster, &one, &gnss}) {
    EXPECT_EQ(r->score.epochs, 289u);
    EXPECT_DOUBLE_EQ(r->score.fixRate, 1.0);
    EXPECT_EQ(r->score.wrongFixRate, 0.0);
    EXPECT_LT(r->score.horizontalRms, 0.0030);
  }
  EXPECT_LT(cluster.score.verticalRms, 0.0030);
  EXPECT_LT(one.score.verticalRms, 0.0034);
  EXPECT_LT(gnss.score.verticalRms, 0.0045);
  EXPECT_LT(cluster.score.verticalRms, 0.8 * gnss.score.verticalRms);  // measured ratio 0.63
  // The tunnel and the overpasses: 12 IMU-only states (Q 7) in the IMU runs, none without.
  // Measured: horizontal RMS 4.6 mm with the cluster, 8.0 mm with IMU 0.
  EXPECT_EQ(cluster.score.bridged, 12u);
  EXPECT_EQ(one.score.bridged, 12u);
  EXPECT_EQ(gnss.score.bridged, 0u);
  EXPECT_LT(cluster.score.bridgedHorizontalRms, 0.0060);
  EXPECT_LT(one.score.bridgedHorizontalRms, 0.0100);
  EXPECT_LT(cluster.score.bridgedHorizontalRms, one.score.bridgedHorizontalRms);
  // Slips (the demo drive's 41 events, most without LLI): every DD ambiguity left after the
  // repairs is fixed; measured: cluster 48 DDs, GNSS-only 90 (more re-acquisitions stay new arcs).
  for (const DemoRun* r : {&cluster, &one, &gnss}) {
    EXPECT_EQ(r->report.fixedAmbiguities, r->report.ddAmbiguities);
    EXPECT_EQ(r->slips.detected, r->slips.injected);
    // Every alarm that was no slip: measured 26, all rejected by the jump test (22 a pre-screen's
    // flag on the other band of a satellite that slipped on one, 4 Melbourne-Wübbena flags).
    EXPECT_EQ(r->slips.falseAlarms, 26u);
    EXPECT_EQ(r->slips.falseNewArcs + r->slips.falseRepairs, 0u);
  }
  EXPECT_EQ(cluster.slips.repairedExact, cluster.slips.injected);
  // The window's head solution (each epoch as it came in): measured 289 of 289 fixed, none wrong,
  // 2.4 / 3.3 mm (2.5 / 3.1 with the whole log's IMU weights; the window takes the first 60 s'),
  // the 12 gap epochs on the IMU, every slip while tracking repaired exactly, and 74 of the 98
  // re-acquisitions (the batch 80).
  EXPECT_EQ(window.score.epochs, 289u);
  EXPECT_GE(window.score.fixRate, 0.996);  // at most one float epoch
  EXPECT_EQ(window.score.wrongFixRate, 0.0);
  EXPECT_LT(window.score.horizontalRms, 0.0030);
  EXPECT_LT(window.score.verticalRms, 0.0040);
  EXPECT_EQ(window.score.bridged, 12u);
  EXPECT_LT(window.score.bridgedHorizontalRms, 0.10);  // measured 61 mm: forward only (the batch 4.6 mm)
  EXPECT_EQ(window.slips.detected, window.slips.injected);
  EXPECT_EQ(window.slips.repairedExact, window.slips.injected);
  EXPECT_EQ(window.slips.falseAlarms, 26u);  // measured: the batch's 26, all rejected
  EXPECT_EQ(window.slips.falseNewArcs + window.slips.falseRepairs, 0u);
  std::size_t reacquiredExact = 0;
  for (const auto& o : window.slips.byOutage) reacquiredExact += o.repairedExact;
  std::cout << "window: re-acquisitions repaired exactly " << reacquiredExact << ", gap epochs h rms "
            << window.score.bridgedHorizontalRms * 1e3 << " mm\n";
  EXPECT_GE(reacquiredExact, 72u);  // measured 74

  // RTKLIB with the demo's own data/rtklib_rtk.conf (G+E+C) and its combined copy, as tools/demo.sh
  // runs it. Measured: forward 62.3 % fixed, 2.2 % of those wrong; combined 84.4 %, 1.6 %.
  if (!haveRnx2rtkp()) GTEST_SKIP() << "rnx2rtkp (Debian package rtklib) not installed: RTKLIB rows not checked";
  std::string conf = readFile(sourceDir() + "/data/rtklib_rtk.conf");
  writeFile(dir + "/rtklib_forward.conf", conf);
  const auto soltype = conf.find("pos1-soltype       =forward");
  ASSERT_NE(soltype, std::string::npos);
  writeFile(dir + "/rtklib_combined.conf", conf.replace(soltype, 27, "pos1-soltype       =combined"));
  const std::string files = " " + dir + "/demo_out/sim/rover.obs " + dir + "/demo_out/sim/base.obs " + dir +
                            "/demo_out/sim/brdc.nav";
  for (const auto& [name, measuredFix] : {std::pair<std::string, double>{"forward", 0.623}, {"combined", 0.844}}) {
    ASSERT_EQ(runCommand("rnx2rtkp -k " + dir + "/rtklib_" + name + ".conf -o " + dir + "/rtklib_" + name + ".pos" + files,
                         &log),
              0)
        << log;
    const auto r = scoreAgainstTruth(io::readPosFile(dir + "/rtklib_" + name + ".pos"), truth);
    std::cout << "demo drive, RTKLIB " << name << ": " << r.epochs << " epochs, fix " << 100.0 * r.fixRate
              << " %, wrong " << 100.0 * r.wrongFixRate << " %, h rms " << r.horizontalRms << " m\n";
    EXPECT_NEAR(r.fixRate, measuredFix, 0.03) << name;
    EXPECT_GT(r.wrongFixRate, 0.005) << name;
    EXPECT_GT(gnss.score.fixRate, r.fixRate + 0.1) << name;
  }
}

}  // namespace
}  // namespace slipguard::test
