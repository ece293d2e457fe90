// Long baselines (issue 24): drives 10, 20 and 40 km from the base (data/sim_long_*km.yaml: G+E+C
// dual frequency, 1 Hz, a baseline-dependent ionosphere and a residual zenith wet delay at each
// receiver), cut to their first 6 minutes for the test's time (the 15-minute runs are
// tools/bench/long_baselines.sh, the README's table). With `ionosphere: auto` and
// `troposphere: auto` the batch estimates both (summary.json says so), fixes every epoch with
// every fixed DD the simulator's integer, at millimetres; the short-baseline model (off / model)
// on the same files fixes nothing at 20 and 40 km and fixes 10 km decimetres off in height;
// RTKLIB combined fixes nothing at 20 km with or without est-stec.
#include "rtklib_reference.h"
#include "solve_test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/ambiguity_scoring.h"
#include "slipguard/io/csv.h"
#include "slipguard/io/truth_file.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <utility>

namespace slipguard::test {
namespace {

struct LongRun {
  io::AccuracyScore score;
  io::AmbiguityScore dd;
  std::string summary;
  std::string outputDir;
};

// The first 6 minutes of data/sim_long_<km>km.yaml, with `extra` appended to the scenario.
std::string simulateLong(int km, const std::string& extra = "") {
  const std::string sim = testSubfolder("sim_" + std::to_string(km) + "km");
  const std::string path = std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_long_" + std::to_string(km) + "km.yaml";
  std::string scenario = readFile(path) + extra;
  scenario.replace(scenario.find("duration_s: 900"), 15, "duration_s: 360");
  sim::runSimulation(sim::parseScenario(scenario, path), sim);
  return sim;
}

LongRun solveLong(const std::string& sim, const std::string& extra, const std::string& name) {
  const io::SolveConfig config = solveYaml("rover: " + sim + "/rover.obs\nbase: " + sim + "/base.obs\nnav: [" + sim +
                                               "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n" + extra,
                                           name);
  LongRun r;
  r.score = scoreAgainstTruth(solutionOf(config), io::readTruthCsv(sim + "/truth.csv"));
  const io::AmbiguityTruthTable integers(io::readAmbiguitiesTruthCsv(sim + "/ambiguities_truth.csv"));
  const auto rows = io::readAmbiguitiesCsv(config.outputDir + "/ambiguities.csv");
  r.dd = io::scoreFixedDds(
      rows, io::simulatedDdTruth(integers, io::commonShifts(io::readSlipsCsv(config.outputDir + "/slips.csv"), integers, rows)));
  r.summary = summaryOf(config);
  r.outputDir = config.outputDir;
  printScore(name, r.score);
  std::cout << "  fixed DDs " << r.dd.fixedDd << ", right " << r.dd.right << ", wrong " << r.dd.wrong << "\n";
  return r;
}

// RMS of the estimated relative zenith wet delay (atmosphere.csv, sat ZWD) minus the
// simulator's rover - base residual (wet_delay_truth.csv), over the epochs of both (m).
double wetDelayErrorRms(const std::string& sim, const std::string& outputDir) {
  std::map<std::string, double> truth;
  io::CsvReader t(sim + "/wet_delay_truth.csv");
  std::vector<std::string> f;
  while (t.next(f)) truth[f[t.column("gpst")]] = t.number(f, t.column("rover_zwd_m")) - t.number(f, t.column("base_zwd_m"));
  io::CsvReader a(outputDir + "/atmosphere.csv");
  double sum = 0.0;
  std::size_t n = 0;
  while (a.next(f)) {
    if (f[a.column("sat")] != "ZWD") continue;
    // Both files write GPST as seconds with decimals; compare them at the truth's 3.
    const std::string time = f[a.column("gpst")].substr(0, f[a.column("gpst")].find('.') + 4);
    const auto it = truth.find(time);
    if (it == truth.end()) continue;
    sum += std::pow(a.number(f, a.column("value_m")) - it->second, 2);
    ++n;
  }
  EXPECT_GT(n, 350u);
  return n ? std::sqrt(sum / static_cast<double>(n)) : 1.0;
}

// The estimated SD ionosphere (atmosphere.csv) against the simulator's rover - base L1 delay
// (ionosphere_truth.csv), each as its departure from the mean of its system's satellites at that
// epoch (a common shift of one system's SD ionosphere is what no DD sees): the RMS of the
// difference and of the truth (m).
std::pair<double, double> ionosphereErrorRms(const std::string& sim, const std::string& outputDir) {
  std::map<std::pair<std::string, std::string>, double> truth;  // (gpst, sat)
  io::CsvReader t(sim + "/ionosphere_truth.csv");
  std::vector<std::string> f;
  while (t.next(f))
    truth[{f[t.column("gpst")], f[t.column("sat")]}] = t.number(f, t.column("rover_l1_m")) - t.number(f, t.column("base_l1_m"));
  std::map<std::pair<std::string, char>, std::vector<std::pair<double, double>>> groups;  // (gpst, system) -> (estimate, truth)
  io::CsvReader a(outputDir + "/atmosphere.csv");
  while (a.next(f)) {
    const std::string sat = f[a.column("sat")], gpst = f[a.column("gpst")];
    const std::string time = gpst.substr(0, gpst.find('.') + 4);
    const auto it = truth.find({time, sat});
    if (sat == "ZWD" || it == truth.end()) continue;
    groups[{time, sat[0]}].emplace_back(a.number(f, a.column("value_m")), it->second);
  }
  double error = 0.0, size = 0.0;
  std::size_t n = 0;
  for (const auto& [key, v] : groups) {
    if (v.size() < 2) continue;
    double me = 0.0, mt = 0.0;
    for (const auto& [e, tr] : v) me += e / v.size(), mt += tr / v.size();
    for (const auto& [e, tr] : v) error += std::pow((e - me) - (tr - mt), 2), size += std::pow(tr - mt, 2), ++n;
  }
  EXPECT_GT(n, 5000u);
  return {std::sqrt(error / std::max<std::size_t>(n, 1)), std::sqrt(size / std::max<std::size_t>(n, 1))};
}

TEST(SolveLongBaseline, EstimatedAtmosphereFixesTenTwentyFortyKm) {
  // Measured (6 min): every epoch fixed at 10, 20 and 40 km, 32 / 32 / 26 DDs all right;
  // horizontal RMS 1.4 / 1.6 / 1.9 mm, vertical 4.1 / 7.1 / 5.9 mm.
  const std::map<int, std::size_t> dds{{10, 32}, {20, 32}, {40, 26}};
  for (const int km : {10, 20, 40}) {
    const std::string sim = simulateLong(km);
    const LongRun r = solveLong(sim, "", std::to_string(km) + "km_auto");
    EXPECT_NE(r.summary.find("\"ionosphere\": \"weighted\""), std::string::npos) << km;
    EXPECT_NE(r.summary.find("\"troposphere\": \"estimate\""), std::string::npos) << km;
    EXPECT_NEAR(summaryNumber(r.summary, "baseline_km"), km, 0.5);
    // atmosphere.csv: per epoch the satellites' ionosphere and the wet delay (one ZWD row each).
    const std::string atmosphere = readFile(r.outputDir + "/atmosphere.csv");
    std::size_t zwd = 0;
    for (auto at = atmosphere.find(",ZWD,"); at != std::string::npos; at = atmosphere.find(",ZWD,", at + 1)) ++zwd;
    EXPECT_EQ(zwd, r.score.epochs) << km;
    EXPECT_GT(std::count(atmosphere.begin(), atmosphere.end(), '\n'), static_cast<long>(8 * r.score.epochs)) << km;
    // The relative wet delay against the simulator's (which maps 1/sin(el), not Niell's):
    // measured RMS 1.6 / 2.5 / 2.1 mm while the truth is 2-6, -32..-23 and 9-14 mm.
    const double wet = wetDelayErrorRms(sim, r.outputDir);
    std::cout << "  relative zenith wet delay: RMS error " << wet * 1e3 << " mm\n";
    EXPECT_LT(wet, 0.004) << km;
    // The ionosphere: measured RMS error 0.44 / 0.61 / 0.62 mm of a truth of 19 / 35 / 53 mm RMS.
    const auto [ionoError, ionoSize] = ionosphereErrorRms(sim, r.outputDir);
    std::cout << "  SD ionosphere (about each system's mean): RMS error " << ionoError * 1e3 << " mm of "
              << ionoSize * 1e3 << " mm\n";
    EXPECT_LT(ionoError, 0.001) << km;
    EXPECT_GT(ionoSize, 0.015) << km;
    EXPECT_DOUBLE_EQ(r.score.fixRate, 1.0) << km;
    EXPECT_EQ(r.score.wrongFixRate, 0.0) << km;
    EXPECT_EQ(r.dd.fixedDd, dds.at(km)) << km;
    EXPECT_EQ(r.dd.wrong, 0u) << km;
    EXPECT_EQ(r.dd.unknown, 0u) << km;
    EXPECT_LT(r.score.horizontalRms, 0.0025) << km;
    EXPECT_LT(r.score.verticalRms, 0.009) << km;
  }
}

// Today's model on the same files (no ionosphere, Saastamoinen only): measured at 10 km every
// epoch fixed with 21 of 32 DDs (all right) but horizontal / vertical RMS 18 / 32 mm (the
// ionosphere left in the carrier), nothing fixed at 20 km. RTKLIB combined at 20 km: 0 % fixed
// with the broadcast ionosphere and with est-stec.
TEST(SolveLongBaseline, TheShortBaselineModelAndRtklibDoNot) {
  const std::string sim10 = simulateLong(10), sim20 = simulateLong(20);
  const LongRun ten = solveLong(sim10, "ionosphere: off\ntroposphere: model\n", "10km_off");
  EXPECT_NE(ten.summary.find("\"ionosphere\": \"off\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(ten.outputDir + "/atmosphere.csv"));
  EXPECT_LT(ten.dd.fixedDd, 25u);
  EXPECT_EQ(ten.dd.wrong, 0u);
  EXPECT_GT(ten.score.horizontalRms, 0.012);
  EXPECT_GT(ten.score.verticalRms, 0.02);
  const LongRun twenty = solveLong(sim20, "ionosphere: off\ntroposphere: model\n", "20km_off");
  EXPECT_EQ(twenty.score.fixRate, 0.0);
  // The scenarios' base_llh_deg.
  const Eigen::Vector3d base = geodeticToEcef({35.1548 * constants::kPi / 180.0, 136.9661 * constants::kPi / 180.0, 60.0});
  const auto truth = io::readTruthCsv(sim20 + "/truth.csv");
  for (const std::string ionoopt : {"brdc", "est-stec"}) {
    const auto rtklib = scoreAgainstTruth(runRtklib(twenty.outputDir, "combined", 1 + 8 + 32, 2, base, sim20 + "/rover.obs",
                                                    sim20 + "/base.obs", sim20 + "/brdc.nav", 15, ionoopt),
                                          truth);
    printScore("RTKLIB combined, 20 km, " + ionoopt, rtklib);
    EXPECT_GT(rtklib.epochs, 350u);
    EXPECT_LT(rtklib.fixRate, 0.05) << ionoopt;
  }
}

// Slips and outages at 20 km: 20 random slip events (26 carrier jumps, 4 in 5 without LLI), trees
// hiding the low southern sky for 30 s, an overpass and an 8 s tunnel. Measured: every epoch
// fixed, 102 of 102 fixed DDs right, h RMS 1.6 mm; all 22 jumps on carriers the solve observed
// (the other 4 below its 15 deg mask) detected and repaired exactly, as with the short-baseline
// model (which fixes nothing here); 18 false alarms, all rejected.
TEST(SolveLongBaseline, SlipsAndOutagesAtTwentyKm) {
  const std::string sim = simulateLong(20, R"(outages:
  - {start_s: 60, duration_s: 30, below_elevation_deg: 35, azimuth_deg: [90, 270], label: trees south}
  - {start_s: 123, duration_s: 2, label: overpass}
  - {start_s: 200, duration_s: 8, label: tunnel}
slips:
  random: {count: 20, start_s: 40, end_s: 350, max_cycles: 10, lli_probability: 0.2, both_bands_probability: 0.3}
)");
  const LongRun r = solveLong(sim, "", "20km_slips");
  io::SolveConfig config;
  config.outputDir = r.outputDir;
  const io::SlipScore slips = slipScoreOf(config, sim + "/slips_truth.csv");
  std::cout << "  slips " << describe(slips) << "\n";
  EXPECT_DOUBLE_EQ(r.score.fixRate, 1.0);
  EXPECT_EQ(r.score.wrongFixRate, 0.0);
  EXPECT_GE(r.dd.fixedDd, 95u);
  EXPECT_EQ(r.dd.wrong, 0u);
  EXPECT_LT(r.score.horizontalRms, 0.0025);
  EXPECT_EQ(slips.injected, 22u);
  EXPECT_EQ(slips.repairedExact, 22u);
  EXPECT_EQ(slips.falseNewArcs + slips.falseRepairs, 0u);
}

// With the 4-IMU cluster at 40 km and an 8 s tunnel: fixed no less than GNSS-only, and the tunnel
// bridged. Measured: both 100 % of 353 epochs fixed with 52 / 52 DDs right (h RMS 1.7 mm with the
// cluster, 1.9 without); the cluster's 8 IMU-only epochs 14 mm RMS, 20 mm at worst.
TEST(SolveLongBaseline, ClusterAtFortyKmFixesAsMuchAndBridgesTheTunnel) {
  const std::string sim = simulateLong(40, "outages:\n  - {start_s: 200, duration_s: 8, label: tunnel}\n");
  const LongRun gnss = solveLong(sim, "", "40km_gnss");
  const LongRun cluster = solveLong(sim, "imu: " + sim + "/imu.csv\ncluster: " + sim + "/cluster.yaml\n", "40km_cluster");
  EXPECT_NE(cluster.summary.find("\"ionosphere\": \"weighted\""), std::string::npos);
  EXPECT_GE(cluster.score.fixRate, gnss.score.fixRate);
  EXPECT_DOUBLE_EQ(gnss.score.fixRate, 1.0);
  for (const LongRun* r : {&gnss, &cluster}) {
    EXPECT_EQ(r->dd.wrong, 0u);
    EXPECT_GE(r->dd.fixedDd, 50u);
    EXPECT_LT(r->score.horizontalRms, 0.0025);
  }
  EXPECT_EQ(gnss.score.bridged, 0u);
  EXPECT_EQ(cluster.score.bridged, 8u);
  EXPECT_LT(cluster.score.bridgedHorizontalRms, 0.02);
}

// The window estimates no atmosphere: asked for, it says so (a counted warning) and solves as
// before (measured at 10 km: 98.3 % fixed with 14 DDs, all right, but h / v RMS 39 / 63 mm).
TEST(SolveLongBaseline, WindowModeWarnsThatItEstimatesNoAtmosphere) {
  const std::string sim = simulateLong(10);
  const LongRun r = solveLong(sim, "mode: window\nionosphere: weighted\n", "10km_window");
  const std::string warnings = r.summary.substr(r.summary.find("\"warnings\""));
  EXPECT_EQ(summaryNumber(warnings, "atmosphere"), 1.0) << warnings;
  EXPECT_GT(r.score.epochs, 350u);
}

}  // namespace
}  // namespace slipguard::test
