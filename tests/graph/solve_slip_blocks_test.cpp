// data/sim_drive_2hz.yaml (the demo drive at 2 Hz, stronger urban multipath, three tunnels, 36
// injected slips on the carriers the solve observes, most without LLI): the batch, deciding its
// slip repairs and checking their cost per decision block (slip_stage.h), repairs at least as
// many of them exactly as the window, and at least 95 %, with the IMU cluster and GNSS-only.
// Measured: batch 36 / 36 with the cluster and GNSS-only, window 36 / 36; every epoch fixed;
// every fixed DD the true integer (batch 54 / 138, window 274); the batch's float DDs 1.15 / 1.01
// of their sigmas (RMS) from the true integers: the simulation's errors are what the model says.
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"
#include "slipguard/io/ambiguity_scoring.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <iostream>

namespace slipguard::test {
namespace {

TEST(SolveSlipBlocks, TwoHertzTunnelDriveBatchRepairsAtLeastAsManyAsTheWindow) {
  const std::string sim = testSubfolder("sim");
  sim::runSimulation(sim::loadScenario(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive_2hz.yaml"), sim);
  const std::string inputs = "rover: " + sim + "/rover.obs\nbase: " + sim + "/base.obs\nnav: [" + sim +
                             "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n";
  const std::string imu = "imu: " + sim + "/imu.csv\ncluster: " + sim + "/cluster.yaml\n";
  const auto truth = io::readTruthCsv(sim + "/truth.csv");
  const io::AmbiguityTruthTable integers(io::readAmbiguitiesTruthCsv(sim + "/ambiguities_truth.csv"));
  std::map<std::string, double> floatErrorRms;
  auto run = [&](const std::string& name, const std::string& yaml) {
    const auto config = solveYaml(yaml, name);
    const io::SlipScore s = slipScoreOf(config, sim + "/slips_truth.csv");
    // Integer level: every fixed DD against the simulator's integers (io/ambiguity_scoring.h).
    const auto rows = io::readAmbiguitiesCsv(config.outputDir + "/ambiguities.csv");
    const io::AmbiguityScore dd = io::scoreFixedDds(
        rows, io::simulatedDdTruth(integers, io::commonShifts(io::readSlipsCsv(config.outputDir + "/slips.csv"), integers, rows)));
    std::cout << name << ": fixed DDs " << dd.fixedDd << ", right " << dd.right << ", wrong " << dd.wrong
              << ", float error RMS " << dd.normalizedFloatErrorRms << " sigma\n";
    EXPECT_EQ(dd.wrong, 0u) << name;
    EXPECT_EQ(dd.unknown, 0u) << name;
    EXPECT_GT(dd.fixedDd, 40u) << name;
    floatErrorRms[name] = dd.normalizedFloatErrorRms;
    const io::AccuracyScore a = scoreAgainstTruth(solutionOf(config), truth);
    std::cout << name << ": " << describe(s) << "; fix " << 100.0 * a.fixRate << " %, h rms " << 1e3 * a.horizontalRms
              << " mm\n";
    EXPECT_EQ(a.wrongFixRate, 0.0) << name;
    EXPECT_EQ(a.fixRate, 1.0) << name;
    return s;
  };
  const io::SlipScore batch = run("batch_cluster", inputs + imu);
  const io::SlipScore batchGnss = run("batch_gnss", inputs);
  const io::SlipScore window = run("window_cluster", inputs + imu + "mode: window\n");
  ASSERT_GE(batch.injected, 30u) << "too few slips on observed carriers to measure";
  EXPECT_EQ(batchGnss.injected, batch.injected);
  for (const io::SlipScore* s : {&batch, &batchGnss}) {
    EXPECT_GE(s->repairedExact, window.repairedExact);
    EXPECT_GE(s->repairedExact, static_cast<std::size_t>(std::ceil(0.95 * s->injected)));
  }
  EXPECT_EQ(batch.repairedExact, batch.injected);  // measured: 36 of 36
  EXPECT_NEAR(floatErrorRms["batch_cluster"], 1.15, 0.1);
  EXPECT_NEAR(floatErrorRms["batch_gnss"], 1.01, 0.1);
}

// The same drive with urban multipath bursts (data/sim_drive_2hz_bursts.yaml: one per satellite
// and minute, 3 s, 3 cm carrier, 1.5 m code). The bursts set the residual steps and pre-screens
// off at their onset, inside and at their end; the batch takes such a run of short pieces as one
// event (burst_stretches.h: their carriers dropped, one jump across). No wrong integer and no
// wrong fix. Measured (36 injected slips on observed carriers, all detected): batch with the
// cluster 26 repaired exactly, 117 arcs broken where nothing slipped, 99.8 % fixed (without the
// stretches: 20, 280, 93.0 %); GNSS-only 30, 94, 74.4 % (26, 210, 74.8 %); window 35, 35 (and
// one repair where nothing slipped, on an arc never held), 90.5 %; every fixed DD right
// (188 / 86 / 403).
TEST(SolveSlipBlocks, MultipathBurstsLeaveNoWrongIntegerAndAreMeasured) {
  const std::string sim = testSubfolder("sim");
  sim::runSimulation(sim::loadScenario(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive_2hz_bursts.yaml"), sim);
  const std::string inputs = "rover: " + sim + "/rover.obs\nbase: " + sim + "/base.obs\nnav: [" + sim +
                             "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n";
  const std::string imu = "imu: " + sim + "/imu.csv\ncluster: " + sim + "/cluster.yaml\n";
  const auto truth = io::readTruthCsv(sim + "/truth.csv");
  const io::AmbiguityTruthTable integers(io::readAmbiguitiesTruthCsv(sim + "/ambiguities_truth.csv"));
  struct Run {
    std::string name, yaml;
    std::size_t minRepaired, maxFalseNewArcs;
    double minFix;
  };
  for (const Run& r : {Run{"batch_cluster", inputs + imu, 25, 125, 0.99}, Run{"batch_gnss", inputs, 29, 100, 0.73},
                       Run{"window_cluster", inputs + imu + "mode: window\n", 33, 40, 0.87}}) {
    const auto config = solveYaml(r.yaml, r.name);
    const io::SlipScore s = slipScoreOf(config, sim + "/slips_truth.csv");
    const io::AccuracyScore a = scoreAgainstTruth(solutionOf(config), truth);
    const auto rows = io::readAmbiguitiesCsv(config.outputDir + "/ambiguities.csv");
    const io::AmbiguityScore dd = io::scoreFixedDds(
        rows, io::simulatedDdTruth(integers, io::commonShifts(io::readSlipsCsv(config.outputDir + "/slips.csv"), integers, rows)));
    std::cout << r.name << " (bursts): " << describe(s) << "; fix " << 100.0 * a.fixRate << " %, wrong " << 100.0 * a.wrongFixRate
              << " %; fixed DDs " << dd.fixedDd << ", wrong " << dd.wrong << "\n";
    EXPECT_EQ(dd.wrong, 0u) << r.name;
    EXPECT_EQ(a.wrongFixRate, 0.0) << r.name;
    EXPECT_GE(s.repairedExact, r.minRepaired) << r.name;
    EXPECT_LE(s.falseNewArcs, r.maxFalseNewArcs) << r.name;
    EXPECT_GE(a.fixRate, r.minFix) << r.name;
    if (r.name.rfind("batch", 0) == 0) {
      const std::string summary = summaryOf(config);
      std::cout << r.name << ": burst stretches " << summaryNumber(summary, "burst_stretches") << ", carrier epochs dropped "
                << summaryNumber(summary, "burst_carrier_epochs_dropped") << "\n";
      EXPECT_GT(summaryNumber(summary, "burst_stretches"), 20.0) << r.name;
    }
  }
}

}  // namespace
}  // namespace slipguard::test
