// A base that records less often than the rover (a CORS every 5 or 30 s): nagoya_static's base
// thinned in the test to every 5th or 30th epoch (its header's INTERVAL set to match). Every
// rover epoch is written, the base's observations interpolated between its epochs
// (gnss/base_interpolation.h), and the rover's arcs go on through them.
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "rtklib_reference.h"
#include "slipguard/io/ambiguity_scoring.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <iostream>
#include <map>

namespace slipguard::test {
namespace {

const Eigen::Vector3d kSimBase(-3817681.1213, 3562839.4311, 3650159.1593);  // sim_drive_a base header
const Eigen::Vector3d kNagoyaBase = geodeticToEcef({35.134707705 * constants::kDegToRad, 136.977577939 * constants::kDegToRad, 104.853});

// The base file with every `step`-th epoch (from the first), into `path`, as a receiver logging
// at that interval writes it: a loss of lock at an epoch left out is flagged at the next one kept.
void thinBase(const std::string& in, const std::string& path, int step) {
  gnss::RinexObsReader reader(in);
  gnss::ObservationHeader header = reader.header();
  header.interval = step * (header.interval > 0 ? header.interval : 1.0);
  gnss::RinexObsWriter writer(path, header, "solve_base_rate_test");
  gnss::ObservationEpoch e;
  std::map<std::pair<gnss::SatId, std::string>, std::uint8_t> pendingLli;
  for (int k = 0; reader.next(e); ++k) {
    for (auto& s : e.satellites)
      for (auto& [code, v] : s.values) {
        if (code[0] != 'L') continue;
        auto& pending = pendingLli[{s.sat, code}];
        pending |= v.lli & 1;
        if (k % step == 0) v.lli |= pending, pending = 0;
      }
    if (k % step == 0) writer.write(e);
  }
  writer.close();
}

TEST(SolveBaseRate, NagoyaWithItsBaseAtFiveAndThirtySeconds) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string scratch = testSubfolder("input");
  const auto clean = scoreAgainstPoint(solutionOf(solveYaml(nagoyaYaml(dir, "[G, E, C, J]", 2), "every_second")), nagoyaRoverTruth());
  printScore("nagoya, base every second", clean);
  struct Case {
    int step;
    double minFix, maxHorizontal, maxVertical;
  };
  // Measured: 5 s 100 % fixed, 1.49 / 2.37 mm; 30 s 100 %, 2.53 / 5.20 mm (every second 1.25 / 1.83).
  for (const Case c : {Case{5, 1.0, 0.0018, 0.0028}, Case{30, 1.0, 0.0030, 0.0060}}) {
    const std::string base = scratch + "/base_" + std::to_string(c.step) + "s.obs";
    thinBase(dir + "/base.obs", base, c.step);
    std::string yaml = nagoyaYaml(dir, "[G, E, C, J]", 2);
    yaml.replace(yaml.find(dir + "/base.obs"), (dir + "/base.obs").size(), base);
    const auto config = solveYaml(yaml, "base_" + std::to_string(c.step));
    const auto solution = solutionOf(config);
    const io::AccuracyScore s = scoreAgainstPoint(solution, nagoyaRoverTruth());
    printScore("nagoya, base every " + std::to_string(c.step) + " s", s);
    const std::string summary = summaryOf(config);
    std::cout << "  interpolated base epochs " << summaryNumber(summary, "interpolated_base_epochs") << "\n";
    EXPECT_EQ(s.epochs, clean.epochs);
    EXPECT_GE(s.fixRate, c.minFix);
    EXPECT_LE(s.horizontalRms, c.maxHorizontal);
    EXPECT_LE(s.verticalRms, c.maxVertical);
    // The window reads the base one epoch ahead of the rover (a file, not a live stream).
    const io::AccuracyScore window =
        scoreAgainstPoint(solutionOf(solveYaml(yaml + "mode: window\n", "window_" + std::to_string(c.step))), nagoyaRoverTruth());
    printScore("  window mode", window);
    EXPECT_EQ(window.epochs, clean.epochs);
    EXPECT_GE(window.fixRate, c.minFix);
    EXPECT_LE(window.horizontalRms, c.maxHorizontal);
    if (haveRnx2rtkp()) {  // RTKLIB combined on the same files (G+E+C+J = navsys 57, L1+L2)
      const auto rtklib = scoreAgainstPoint(runRtklib(config.outputDir, "combined", 57, 2, kNagoyaBase, dir + "/rover.obs", base,
                                                      dir + "/base.nav"),
                                            nagoyaRoverTruth());
      printScore("  RTKLIB combined, same files", rtklib);
      EXPECT_GE(s.fixRate, rtklib.fixRate);
    }
    EXPECT_EQ(summaryNumber(summary, "interpolated_base_epochs"), static_cast<double>(clean.epochs - (clean.epochs + c.step - 1) / c.step));
  }
}

// A moving rover: sim_drive_a (GNSS-only, 1 Hz, slips and outages) against its base thinned to
// every 30 s. The base's own epochs are the same; what changes is only the base between them.
TEST(SolveBaseRate, SimDriveAWithItsBaseAtThirtySeconds) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string scratch = testSubfolder("input");
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  const std::string yaml = "rover: " + dir + "/rover.obs\nbase: %BASE%\nnav: [" + dir +
                           "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n";
  auto withBase = [&](const std::string& base) {
    std::string y = yaml;
    return y.replace(y.find("%BASE%"), 6, base);
  };
  const auto every = scoreAgainstTruth(solutionOf(solveYaml(withBase(dir + "/base.obs"), "every_second")), truth);
  thinBase(dir + "/base.obs", scratch + "/base_30s.obs", 30);
  const auto config = solveYaml(withBase(scratch + "/base_30s.obs"), "base_30");
  const auto s = scoreAgainstTruth(solutionOf(config), truth);
  printScore("sim_drive_a, base every second", every);
  printScore("sim_drive_a, base every 30 s", s);
  EXPECT_EQ(s.epochs, every.epochs);
  EXPECT_EQ(s.wrongFixRate, 0.0);
  EXPECT_GE(s.fixRate, 0.99);  // measured 100 %, 3.93 / 15.96 mm (every second 3.83 / 16.50)
  EXPECT_LT(s.horizontalRms, 0.0045);
  if (haveRnx2rtkp()) {
    const auto rtklib = scoreAgainstTruth(runRtklib(config.outputDir, "combined", 1 + 8 + 32, 2, kSimBase, dir + "/rover.obs",
                                                    scratch + "/base_30s.obs", dir + "/brdc.nav"),
                                          truth);
    printScore("  RTKLIB combined, same files", rtklib);
    EXPECT_GE(s.fixRate, rtklib.fixRate);
  }
}

// A 10 Hz rover against a 1 Hz base: the demo drive's first 90 s simulated at 10 Hz (both
// receivers), the base thinned to every 10th epoch. Every 10 Hz epoch is written and fixed as
// with the 10 Hz base, and every fixed DD is the simulator's integer (measured 30 of 30).
TEST(SolveBaseRate, TenHertzRoverOneHertzBase) {
  const std::string sim = testSubfolder("sim");
  std::string scenario = readFile(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive.yaml");
  scenario.replace(scenario.find("duration_s: 300"), 15, "duration_s: 90");
  const std::string rate = "  rate_hz: 1 ";
  scenario.replace(scenario.find(rate), rate.size(), "  rate_hz: 10");
  sim::runSimulation(sim::parseScenario(scenario, std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive.yaml"), sim);
  thinBase(sim + "/base.obs", sim + "/base_1hz.obs", 10);
  const auto truth = io::readTruthCsv(sim + "/truth.csv");
  const std::string common = "rover: " + sim + "/rover.obs\nnav: [" + sim + "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n";
  const auto full = scoreAgainstTruth(solutionOf(solveYaml(common + "base: " + sim + "/base.obs\n", "base_10hz")), truth);
  const auto config = solveYaml(common + "base: " + sim + "/base_1hz.obs\n", "base_1hz");
  const auto thinned = scoreAgainstTruth(solutionOf(config), truth);
  printScore("10 Hz rover, 10 Hz base", full);
  printScore("10 Hz rover, 1 Hz base", thinned);
  EXPECT_EQ(thinned.epochs, full.epochs);
  EXPECT_GE(thinned.fixRate, full.fixRate - 0.01);
  EXPECT_EQ(thinned.wrongFixRate, 0.0);
  // Integer level: every fixed DD against the simulator's integers (io/ambiguity_scoring.h).
  const io::AmbiguityTruthTable integers(io::readAmbiguitiesTruthCsv(sim + "/ambiguities_truth.csv"));
  const auto rows = io::readAmbiguitiesCsv(config.outputDir + "/ambiguities.csv");
  const io::AmbiguityScore dd = io::scoreFixedDds(
      rows, io::simulatedDdTruth(integers, io::commonShifts(io::readSlipsCsv(config.outputDir + "/slips.csv"), integers, rows)));
  std::cout << "  fixed DDs " << dd.fixedDd << ", right " << dd.right << ", wrong " << dd.wrong << "\n";
  EXPECT_GT(dd.fixedDd, 20u);
  EXPECT_EQ(dd.wrong, 0u);
  EXPECT_EQ(dd.unknown, 0u);
  EXPECT_LT(thinned.horizontalRms, full.horizontalRms + 0.001);
}

}  // namespace
}  // namespace slipguard::test
