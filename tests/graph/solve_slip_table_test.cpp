// Issue 10's table "the cluster makes the difference": data/sim_slip_outages.yaml (a 250 s drive,
// five all-satellite GNSS gaps of 1, 2, 5, 10, 20 s, 47 carrier slips without LLI while
// tracking) solved with the 4-IMU cluster, with IMU 0 alone and without IMU; slips scored by size
// and re-acquisitions by outage length, beside what `compare-imus` predicts from the same log's
// noise (smallest detectable slip, longest bridged gap). The test prints the table's rows.
#include "solve_test_support.h"

#include "slipguard/imu/noise_model.h"
#include "slipguard/ins/imu_comparison.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <tuple>

namespace slipguard::test {
namespace {

constexpr double kScenarioLatDeg = 35.1548;  // base_llh_deg of the scenario
constexpr double kOutagesS[5] = {1, 2, 5, 10, 20};

/// Re-acquisitions of one outage length scored in double differences. After a gap in which every
/// satellite is lost, only the DD jumps are observable: a common integer on every re-acquired
/// carrier of one system and signal cancels in each DD (the receiver's phase bias takes it), so
/// the repair is exact when repaired - true cycles is one constant per system and signal.
struct DdOutageScore {
  std::size_t reacquired = 0, repaired = 0, exact = 0, wrong = 0, newArc = 0;
  std::size_t evaluateExact = 0;  // io::scoreSlips' count (DD-aware through the common_shift note), for comparison
};

std::array<DdOutageScore, 5> scoreReacquisitionsInDd(const std::string& slipsCsv, const std::string& truthCsv,
                                                     const gnss::CarrierOutages& outages) {
  const auto decisions = io::readSlipsCsv(slipsCsv);
  // (outage class, system, signal) -> offsets of the repaired carriers
  std::map<std::tuple<int, char, std::string>, std::vector<long>> offsets;
  std::array<DdOutageScore, 5> out{};
  for (const io::SlipTruth& t : io::readSlipsTruthCsv(truthCsv)) {
    if (t.kind != "reacquisition") continue;
    const auto gap = outages.before(t.sat, t.signal, t.time);
    if (!gap) continue;
    const int k = io::outageClass(*gap);
    if (k < 0 || k >= 5) continue;
    DdOutageScore& s = out[k];
    ++s.reacquired;
    const io::SlipDecision* kept = nullptr;
    for (const auto& d : decisions)
      if (d.sat == t.sat && d.signal == t.signal && std::abs(d.time - t.time) <= 0.5 && d.status != "rejected") kept = &d;
    if (!kept) continue;
    if (kept->status != "repaired" || !kept->repairedCycles) {
      ++s.newArc;
      continue;
    }
    ++s.repaired;
    offsets[{k, t.sat[0], t.signal}].push_back(*kept->repairedCycles - t.cycles);
  }
  for (const auto& [key, list] : offsets) {
    std::map<long, std::size_t> count;
    for (long o : list) ++count[o];
    // A lone repaired carrier of its system and signal forms no DD with another repaired one:
    // neither exact nor wrong.
    if (list.size() < 2) continue;
    std::size_t common = 0;
    for (const auto& [o, n] : count) common = std::max(common, n);
    out[std::get<0>(key)].exact += common;
    out[std::get<0>(key)].wrong += list.size() - common;
  }
  return out;
}

struct TableRow {
  std::string name;
  io::SlipScore slips;
  std::array<DdOutageScore, 5> outages{};
  double longestExactS = 0;  // longest outage with every re-acquired carrier repaired exactly (DD)
  double fixRate = 0, wrongFixRate = 0;
};

TableRow solveRow(io::SolveConfig config, const std::string& out, const std::string& sim, const std::string& name,
                  const gnss::CarrierOutages& outages, const std::vector<io::TruthRecord>& truth) {
  config.outputDir = out;
  WarningLog warnings;
  warnings.setSink(nullptr);
  graph::runSolve(config, warnings);
  TableRow r;
  r.name = name;
  r.slips = slipScoreOf(config, sim + "/slips_truth.csv", config.rover);
  r.outages = scoreReacquisitionsInDd(out + "/slips.csv", sim + "/slips_truth.csv", outages);
  for (int k = 0; k < 5; ++k) r.outages[static_cast<std::size_t>(k)].evaluateExact = r.slips.byOutage[k].repairedExact;
  for (int k = 0; k < 5; ++k) {
    const DdOutageScore& o = r.outages[k];
    if (o.reacquired == 0 || o.exact != o.reacquired) break;
    r.longestExactS = kOutagesS[k];
  }
  const auto score = scoreAgainstTruth(solutionOf(config), truth);
  r.fixRate = score.fixRate, r.wrongFixRate = score.wrongFixRate;
  return r;
}

std::string fraction(std::size_t a, std::size_t b) { return std::to_string(a) + "/" + std::to_string(b); }

void printTable(const std::vector<TableRow>& rows, const std::vector<ins::ImuComparisonRow>& predicted) {
  std::cout << "\nslip table (data/sim_slip_outages.yaml): detected / repaired exactly of the injected slips by size\n"
               "| run | 1 cycle | 2 | 3-5 | >5 | false alarms | fix % | wrong-fix % |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    std::cout << "| " << r.name;
    for (const auto& s : r.slips.bySize)
      std::cout << " | " << fraction(s.detected, s.injected) << ", " << fraction(s.repairedExact, s.injected);
    std::cout << " | " << r.slips.falseAlarms << " | " << 100 * r.fixRate << " | " << 100 * r.wrongFixRate << " |\n";
  }
  std::cout << "\nre-acquired carriers after an all-satellite gap, repaired exactly in DD (wrong in DD; "
               "evaluate's count) by outage\n"
               "| run | 1 s | 2 s | 5 s | 10 s | 20 s | longest all exact |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    std::cout << "| " << r.name;
    for (const auto& o : r.outages)
      std::cout << " | " << fraction(o.exact, o.reacquired) << " (" << o.wrong << "; " << o.evaluateExact << ")";
    std::cout << " | " << (r.longestExactS > 0 ? std::to_string(static_cast<int>(r.longestExactS)) + " s" : "< 1 s")
              << " |\n";
  }
  std::cout << "\ncompare-imus on the same log (noise from its static first 28 s; lat " << kScenarioLatDeg
            << " deg, 0.1 % false alarms, 80 % power):\n"
               "| IMU | min slip L1 after 1 / 10 s (cyc) | min slip WL after 1 / 10 s (cyc) | gap L1 (s) | gap WL (s) |\n"
               "|---|---|---|---|---|\n";
  char line[200];
  for (const auto& p : predicted) {
    std::snprintf(line, sizeof line, "| %s | %.2f / %.2f | %.2f / %.2f | %.1f | %.1f |\n", p.option.label.c_str(),
                  p.slipL1After1s, p.slipL1After10s, p.slipWlAfter1s, p.slipWlAfter10s, p.gapL1S, p.gapWideLaneS);
    std::cout << line;
  }
}

ins::ImuOption noiseOption(const std::string& key, const std::string& label, const std::string& yaml) {
  ins::ImuOption o;
  o.key = key, o.label = label, o.noiseSource = yaml;
  o.noise = imu::readImuNoiseModel(yaml);
  return o;
}

TEST(SolveSlipTable, ClusterRepairsReacquisitionsAfterLongerGapsThanOneImuOrNone) {
  const std::string dir = scratchDir(), sim = dir + "/sim";
  std::string log;
  ASSERT_EQ(runCommand(slipguardBinary() + " --quiet simulate " + sourceDir() + "/data/sim_slip_outages.yaml -o " + sim, &log), 0)
      << log;
  // What compare-imus predicts, from the noise of this log's static start (as tools/demo.sh).
  const std::string fuse = slipguardBinary() + " --quiet fuse " + sim + "/imu.csv --cluster " + sim + "/cluster.yaml ";
  ASSERT_EQ(runCommand(fuse + "-o " + dir + "/fused.csv --noise " + dir + "/cluster_noise.yaml --noise-window 0 28", &log), 0) << log;
  ASSERT_EQ(runCommand(fuse + "--imus 0 -o " + dir + "/single.csv --noise " + dir + "/single_noise.yaml --noise-window 0 28", &log), 0)
      << log;
  ins::GapAnalysisOptions gap;  // compare-imus's defaults but the scenario's latitude
  gap.latitude = kScenarioLatDeg * M_PI / 180.0;
  const auto predicted = ins::compareImus(
      {noiseOption("single", "1 x MPU6050", dir + "/single_noise.yaml"),
       noiseOption("cluster", "4 x MPU6050 cluster", dir + "/cluster_noise.yaml")},
      gap);

  writeFile(dir + "/solve.yaml", "rover: sim/rover.obs\nbase: sim/base.obs\nnav: [sim/brdc.nav]\nbase_position: header\nimu: sim/imu.csv\n"
                                 "cluster: sim/cluster.yaml\nsystems: [G, E, C]\nfrequencies: 2\nelevation_mask_deg: 15\n"
                                 "output_dir: solve\n");
  const io::SolveConfig config = io::readSolveConfig(dir + "/solve.yaml");
  ASSERT_EQ(config.maxImuBridgeSeconds, 30.0) << "the 20 s gap must get IMU-only states";
  ASSERT_EQ(config.maxSlipRepairGapSeconds, 60.0) << "every gap's re-acquisitions are candidates for repair";
  const gnss::CarrierOutages outages(config.rover);
  const auto truth = io::readTruthCsv(sim + "/truth.csv");
  io::SolveConfig single = config, none = config;
  single.imuSelect = {0};
  none.imu.clear(), none.cluster.clear();
  const std::vector<TableRow> rows = {solveRow(config, dir + "/cluster", sim, "4-IMU cluster", outages, truth),
                                      solveRow(single, dir + "/imu0", sim, "IMU 0 alone", outages, truth),
                                      solveRow(none, dir + "/gnss", sim, "no IMU (pre-screens only)", outages, truth)};
  printTable(rows, predicted);
  const TableRow &cluster = rows[0], &one = rows[1], &gnss = rows[2];

  // Measured (all three runs): 47 slips while tracking (13 of 1 cycle, 7 of 2, 13 of 3-5, 14 of
  // more), every one detected and repaired exactly, no false alarm, every epoch fixed: at 1 Hz
  // with 18 satellites the geometry-free jump and the batch residual step catch them all
  // (4 of the 1-cycle events are on both bands); so the IMU does not change this half of the table.
  for (const TableRow& r : rows) {
    EXPECT_EQ(r.slips.injected, 47u) << r.name;
    EXPECT_EQ(r.slips.bySize[0].injected, 13u) << r.name;
    for (const auto& s : r.slips.bySize) {
      EXPECT_EQ(s.detected, s.injected) << r.name;
      EXPECT_EQ(s.repairedExact, s.injected) << r.name;
    }
    // Every alarm that was no slip: measured 33 in each run, all rejected by the jump test.
    EXPECT_EQ(r.slips.falseAlarms, 33u) << r.name;
    EXPECT_EQ(r.slips.falseNewArcs + r.slips.falseRepairs, 0u) << r.name;
    EXPECT_DOUBLE_EQ(r.fixRate, 1.0) << r.name;
    EXPECT_EQ(r.wrongFixRate, 0.0) << r.name;
    for (const auto& o : r.outages) {
      EXPECT_EQ(o.reacquired, 36u) << r.name;  // 18 satellites x 2 carriers after each gap
      EXPECT_EQ(o.wrong, 0u) << r.name;        // a repair is exact in DD or not made
      EXPECT_EQ(o.evaluateExact, o.exact) << r.name;  // evaluate agrees with this independent count
    }
  }
  // Re-acquisitions (measured, repaired exactly in DD of 36): cluster 36 36 36 36 17, IMU 0
  // 36 36 36 26 13, no IMU 13 13 12 12 12 (the rest stay new arcs).
  EXPECT_EQ(cluster.longestExactS, 10.0);
  EXPECT_EQ(one.longestExactS, 5.0);
  EXPECT_EQ(gnss.longestExactS, 0.0);
  EXPECT_GE(cluster.outages[4].exact, 14u);
  EXPECT_GE(one.outages[3].exact, 22u);
  EXPECT_LT(one.outages[3].exact, 36u);
  EXPECT_GE(one.outages[4].exact, 10u);
  EXPECT_LT(one.outages[4].exact, cluster.outages[4].exact + 2);
  for (const auto& o : gnss.outages) {
    EXPECT_GE(o.exact, 10u);
    EXPECT_LE(o.exact, 16u);
  }

  // Predicted beside measured: compare-imus bridges 2.1 / 4.6 s (IMU 0, L1 / wide lane) and
  // 3.2 / 6.7 s (cluster); the smoother repairs after 5 s and 10 s: the batch sees both sides of
  // the gap, where the prediction free-runs from one. Its smallest detectable slip after 1 s,
  // 0.15 / 0.14 cycles on L1, is below the 1 cycle every run detects.
  ASSERT_EQ(predicted.size(), 2u);
  EXPECT_NEAR(predicted[0].gapWideLaneS, 4.6, 0.7);
  EXPECT_NEAR(predicted[1].gapWideLaneS, 6.7, 1.0);
  EXPECT_GT(predicted[1].gapWideLaneS, predicted[0].gapWideLaneS);
  EXPECT_GE(one.longestExactS, predicted[0].gapWideLaneS);
  EXPECT_GE(cluster.longestExactS, predicted[1].gapWideLaneS);
  for (const auto& p : predicted) EXPECT_LT(p.slipL1After1s, 1.0) << p.option.label;
}

}  // namespace
}  // namespace slipguard::test
