// The sliding window (graph/window_smoother.h, graph/window_run.h) on real and simulated data:
// against the batch smoother on the same files, against RTKLIB's forward filter (the fair
// real-time comparison), slips inside the window, bad input while streaming.
#include "rtklib_reference.h"
#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/graph/window_run.h"
#include "slipguard/graph/window_smoother.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iostream>

namespace slipguard::test {
namespace {

const Eigen::Vector3d kNagoyaRover = geodeticToEcef({35.13469901 * constants::kDegToRad, 136.97757549 * constants::kDegToRad, 104.8626});
const Eigen::Vector3d kSimBase(-3817681.1213, 3562839.4311, 3650159.1593);  // sim_drive_a base header

std::string nagoyaYaml(const std::string& dir, const std::string& rover = "") {
  return "rover: " + (rover.empty() ? dir + "/rover.obs" : rover) + "\nbase: " + dir + "/base.obs\nnav: [" + dir +
         "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\nsystems: [G, E, C, J]\n";
}

std::string simYaml(const std::string& dir) {
  return "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir + "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n";
}

void print(const std::string& name, const io::AccuracyScore& s) {
  std::cout << name << ": " << s.epochs << " epochs, fix " << 100.0 * s.fixRate << " %, h rms " << s.horizontalRms * 1e3
            << " mm, v rms " << s.verticalRms * 1e3 << " mm, wrong fixes " << 100.0 * s.wrongFixRate << " %\n";
}

// With a window longer than the session nothing is marginalised: the final window is the batch
// problem (same factors) and its float solution is the batch's float solution.
TEST(WindowSmoother, WindowLongerThanTheSessionEqualsTheBatchFloatSolution) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string scratch = testSubfolder("equal");
  writeFile(scratch + "/solve.yaml", nagoyaYaml(dir));
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  graph::Session session = graph::readSession(config, warnings);
  session.epochs.resize(40);
  graph::SmootherOptions smoother = graph::smootherOptions(config, session.interval);
  // Both to convergence (not the 0.1 sigma steps a solve normally stops at): the window's
  // finish() solves its last window so.
  smoother.problem.settledCostChange = 1e-9;

  graph::SessionProblem batch(session, smoother.problem);
  batch.setRobust(false);
  batch.solve();
  batch.setRobust(true);
  batch.solve();

  graph::WindowOptions options;
  options.smoother = smoother;
  options.windowSeconds = 1e6;
  options.slipRepair = false;
  options.fixAmbiguities = false;
  graph::WindowSmoother window(session, options);
  for (const auto& e : session.epochs) window.add(e);
  EXPECT_EQ(window.statistics().marginalized, 0u);
  const auto states = window.finish();
  ASSERT_EQ(states.size(), session.epochs.size());
  double worst = 0;
  for (std::size_t k = 0; k < states.size(); ++k)
    worst = std::max(worst, (states[k].position - batch.antennaPosition(static_cast<int>(k))).norm());
  std::cout << "window (no marginalisation) vs batch float: largest position difference " << worst * 1e6 << " um\n";
  EXPECT_LT(worst, 2e-5);  // measured 12.6 um (the solvers' stopping tolerances)
}

// A 10 s window over nagoya_static processed as kinematic: the head solution (each epoch as it
// comes in) beside the batch smoother and RTKLIB forward on the same files.
TEST(WindowSmoother, NagoyaHeadSolutionBesideBatchAndRtklibForward) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const auto config = solveYaml(nagoyaYaml(dir) + "mode: window\n", "window");
  const auto head = scoreAgainstPoint(solutionOf(config), kNagoyaRover);
  const auto lagged = scoreAgainstPoint(io::readPosFile(config.outputDir + "/solution_lagged.pos"), kNagoyaRover);
  print("nagoya window head", head);
  print("nagoya window lagged", lagged);
  EXPECT_EQ(head.epochs, 301u);
  EXPECT_GE(head.fixRate, 0.99);  // measured 100 %
  EXPECT_LT(head.horizontalRms, 0.0016);  // measured 1.3 mm (batch 1.25)
  EXPECT_LT(head.verticalRms, 0.0023);    // measured 1.9 mm (batch 1.83)
  EXPECT_GE(lagged.fixRate, head.fixRate);
  EXPECT_EQ(head.wrongFixRate, 0.0);
  // In real time only what was broadcast by each epoch: the nav file's one C09 record went out at
  // 08:26:02 GPST (116748 s BDT), after the last epoch (08:25:00): C09 waits all 301 epochs (the
  // batch uses it).
  EXPECT_EQ(summaryNumber(summaryOf(config), "satellite_epochs_awaiting_ephemeris"), 301.0);
  const auto batch = scoreAgainstPoint(solutionOf(solveYaml(nagoyaYaml(dir), "batch")), kNagoyaRover);
  EXPECT_GE(head.fixRate, batch.fixRate - 0.03);
  if (haveRnx2rtkp()) {
    const Eigen::Vector3d base = geodeticToEcef({35.134707705 * constants::kDegToRad, 136.977577939 * constants::kDegToRad, 104.853});
    const auto forward = scoreAgainstPoint(runRtklib(config.outputDir, "forward", 1 + 8 + 16 + 32, 2, base,
                                                     dir + "/rover.obs", dir + "/base.obs", dir + "/base.nav"),
                                           kNagoyaRover);
    print("nagoya RTKLIB forward", forward);
    EXPECT_GE(head.fixRate, forward.fixRate);
  }
}

// sim_drive_a GNSS-only through the window: 32 slips while tracking (simulated, LLI on none of
// them), outages of 2 s and an 8 s tunnel; its head solution beside the batch and RTKLIB forward.
TEST(WindowSmoother, SimDriveSlipsRepairedInsideTheWindow) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const auto config = solveYaml(simYaml(dir) + "mode: window\n", "window");
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  const auto head = scoreAgainstTruth(solutionOf(config), truth);
  print("sim_drive_a window head (GNSS-only)", head);
  EXPECT_GE(head.epochs, 350u);
  EXPECT_GE(head.fixRate, 0.99);  // measured 100 %
  EXPECT_LE(head.wrongFixRate, 0.0);
  EXPECT_LT(head.horizontalRms, 0.0045);  // measured 3.85 mm (batch 3.83)

  const auto slips = slipScoreOf(config, dir + "/slips_truth.csv");
  std::cout << "sim_drive_a window slips: " << describe(slips) << "\n";
  EXPECT_EQ(slips.injected, 32u);
  EXPECT_EQ(slips.detected, 32u);
  EXPECT_EQ(slips.repairedExact, 32u);
  EXPECT_EQ(slips.falseAlarms, 16u);  // measured: all rejected (pre-screen flags cleared by the jump test)
  EXPECT_EQ(slips.falseNewArcs + slips.falseRepairs, 0u);
  // Every repair within 2 epochs of its slip (the window's repair latency).
  const std::string summary = summaryOf(config);
  // The drive starts at 08:25:00, C09's ephemeris is broadcast at 08:26:02: it waits 62 epochs,
  // then is used (the other late records are newer toes of satellites already in use).
  EXPECT_EQ(summaryNumber(summary, "satellite_epochs_awaiting_ephemeris"), 62.0);
  const auto number = [&](const std::string& key) { return summaryNumber(summary, key); };
  EXPECT_EQ(number("repaired"), number("repaired_within_2_epochs"));
  EXPECT_LE(number("repair_latency_epochs_max"), 2.0);

  const auto batch = scoreAgainstTruth(solutionOf(solveYaml(simYaml(dir), "batch")), truth);
  print("sim_drive_a batch (GNSS-only)", batch);
  EXPECT_GE(head.fixRate, batch.fixRate - 0.03);
  if (haveRnx2rtkp()) {
    const auto forward = scoreAgainstTruth(
        runRtklib(config.outputDir, "forward", 1 + 8 + 32, 2, kSimBase, dir + "/rover.obs", dir + "/base.obs", dir + "/brdc.nav"),
        truth);
    print("sim_drive_a RTKLIB forward", forward);
    EXPECT_GT(head.fixRate, forward.fixRate + 0.2);
    EXPECT_LE(head.wrongFixRate, forward.wrongFixRate);
  }
}

// A rover file cut in the middle of its last epoch: the reader skips that epoch with a counted
// warning, the window solves every complete one.
TEST(WindowSmoother, TruncatedLastEpochIsSkippedAndTheRunGoesOn) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string scratch = testSubfolder("truncated");
  const std::string text = readFile(dir + "/rover.obs");
  std::size_t cut = 0;
  for (int epochs = 0; epochs < 31; ++epochs) cut = text.find("\n>", cut + 1);
  ASSERT_NE(cut, std::string::npos);
  const std::size_t mid = text.find('\n', text.find('\n', cut + 1) + 1) + 20;  // in its second satellite line
  writeFile(scratch + "/rover.obs", text.substr(0, mid));
  writeFile(scratch + "/solve.yaml", nagoyaYaml(dir, scratch + "/rover.obs") + "mode: window\n");
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  const graph::SolveRunReport r = graph::runSolve(config, warnings);
  EXPECT_EQ(r.epochs, 30u);
  EXPECT_EQ(r.fixedEpochs, 30u);
  EXPECT_GE(warnings.count("rinex_obs"), 1u);
  EXPECT_EQ(solutionOf(config).size(), 30u);
}

/// `obs` cut after its first `epochs` epochs (RINEX 3: epoch lines start with '>').
std::string firstEpochs(const std::string& obs, int epochs) {
  const std::string text = readFile(obs);
  std::size_t cut = 0;
  for (int k = 0; k <= epochs; ++k) {
    cut = text.find("\n>", cut + 1);
    if (cut == std::string::npos) return text;
  }
  return text.substr(0, cut + 1);
}

// A base that stops mid-session: the rover goes on, each epoch flagged (Q 5, its single-point
// position) with the age of differential growing, and the run ends normally.
TEST(WindowSmoother, BaseThatStopsLeavesTheRoverOnItsOwnFlagged) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string scratch = testSubfolder("base_stops");
  writeFile(scratch + "/base.obs", firstEpochs(dir + "/base.obs", 150));
  std::string yaml = nagoyaYaml(dir) + "mode: window\n";
  yaml.replace(yaml.find(dir + "/base.obs"), (dir + "/base.obs").size(), scratch + "/base.obs");
  writeFile(scratch + "/solve.yaml", yaml);
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  const graph::SolveRunReport r = graph::runSolve(config, warnings);
  EXPECT_EQ(warnings.count("base_ended"), 1u);
  const auto rows = solutionOf(config);
  ASSERT_EQ(rows.size(), 301u);
  std::size_t fixed = 0, single = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k < 150) fixed += rows[k].quality == 1;
    if (k >= 150) {
      single += rows[k].quality == 5;
      EXPECT_NEAR(rows[k].age, rows[k].time - rows[149].time, 1e-6) << k;
    }
  }
  EXPECT_EQ(fixed, 150u);
  EXPECT_EQ(single, 151u);
  EXPECT_EQ(r.fixedEpochs, 150u);
  // Their single-point positions: metres, not the centimetres of a fix (nothing pretends otherwise).
  EXPECT_LT((rows[200].ecef - kNagoyaRover).norm(), 10.0);
}

// sim_drive_a with the 4-IMU cluster through the window: the IMU aligns first (the heading
// needs motion: the epochs until then wait and go through at that moment), each state is the
// IMU's prediction from the one before, GNSS gaps get IMU-only states (Q 7), and the slips after
// the whole-sky 2 s outage are repaired in differences (the common shift: no DD sees it).
TEST(WindowSmoother, SimDriveWithTheImuClusterBesideBatch) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string imu = "imu: " + dir + "/imu.csv\ncluster: " + dir + "/cluster.yaml\n";
  const auto config = solveYaml(simYaml(dir) + imu + "mode: window\n", "window");
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  const auto head = scoreAgainstTruth(solutionOf(config), truth);
  print("sim_drive_a window head (cluster)", head);
  EXPECT_GE(head.epochs, 350u);
  // Measured 99.7 %: 1 float epoch, its solve ended on the iteration budget (100 % with the IMU
  // weights of the whole log; the window takes them from the log's first 60 s).
  EXPECT_GE(head.fixRate, 0.995);
  EXPECT_EQ(head.wrongFixRate, 0.0);
  EXPECT_LT(head.horizontalRms, 0.0042);  // measured 3.66 mm (batch 3.40)
  EXPECT_EQ(head.bridged, 10u);     // the 2 s outage and the 8 s tunnel
  const auto slips = slipScoreOf(config, dir + "/slips_truth.csv", dir + "/rover.obs");
  std::cout << "sim_drive_a window slips (cluster): " << describe(slips) << "\n";
  EXPECT_EQ(slips.detected, 32u);
  EXPECT_EQ(slips.repairedExact, 32u);
  EXPECT_EQ(slips.falseAlarms, 16u);  // measured: all rejected
  EXPECT_EQ(slips.falseNewArcs + slips.falseRepairs, 0u);
  const auto& after2s = slips.byOutage[io::outageClass(2.0)];
  std::cout << "re-acquisitions after <= 2 s: " << after2s.repairedExact << " of " << after2s.reacquired
            << " exact; after the 8 s tunnel: " << slips.byOutage[io::outageClass(10.0)].repairedExact << " of "
            << slips.byOutage[io::outageClass(10.0)].reacquired << "\n";
  EXPECT_EQ(after2s.repairedExact, 52u);  // measured 52 of 52 (batch 52 of 52)
  // After the 8 s tunnel both sides get held (the new arcs a few epochs on, the old ones kept
  // meanwhile): the jumps' differences are then known to 2e-3 cycles. Measured 54 of 54 (batch 54).
  EXPECT_EQ(slips.byOutage[io::outageClass(10.0)].repairedExact, 54u);
  const auto batch = scoreAgainstTruth(solutionOf(solveYaml(simYaml(dir) + imu, "batch")), truth);
  print("sim_drive_a batch (cluster)", batch);
  EXPECT_GE(head.fixRate, batch.fixRate - 0.02);
}

// With the IMU, rover epochs after the base stops are IMU-only states (Q 7) for max_imu_bridge_s,
// then single-point positions (Q 5).
TEST(WindowSmoother, BaseThatStopsIsBridgedByTheImuThenSingle) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string scratch = testSubfolder("base_stops_imu");
  writeFile(scratch + "/base.obs", firstEpochs(dir + "/base.obs", 200));
  writeFile(scratch + "/solve.yaml", "rover: " + dir + "/rover.obs\nbase: " + scratch + "/base.obs\nnav: [" + dir +
                                         "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\nimu: " + dir + "/imu.csv\ncluster: " + dir +
                                         "/cluster.yaml\nmode: window\nmax_imu_bridge_s: 10\n");
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  graph::runSolve(config, warnings);
  const auto rows = solutionOf(config);
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  std::size_t bridged = 0, single = 0;
  double worstBridged = 0;
  GpsTime lastBase;
  for (const auto& row : rows)
    if (row.age < 1e-3) lastBase = row.time;
  for (const auto& row : rows) {
    if (row.time - lastBase <= 0) continue;
    Eigen::Vector3d p;
    if (row.quality == 7 && io::interpolateTruth(truth, row.time, p)) {
      ++bridged;
      worstBridged = std::max(worstBridged, (row.ecef - p).norm());
    }
    single += row.quality == 5;
  }
  std::cout << "after the base stops: " << bridged << " IMU-only epochs (worst " << worstBridged * 100
            << " cm off truth), then " << single << " single\n";
  EXPECT_EQ(bridged, 10u);
  EXPECT_GT(single, 100u);
  EXPECT_LT(worstBridged, 0.2);  // measured 13 cm after 10 s on the cluster
}

// An IMU that stops for 3 s mid-drive (sim_drive_a's log without 08:27:30-08:27:33, after the
// alignment): no crash, the gap warned and counted in summary.json, the states across it tied by
// the motion model and an attitude random walk, the run goes on, its fixed epochs still right.
TEST(WindowSmoother, ImuGapIsBridgedByTheMotionModelAndTheRunGoesOn) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string scratch = testSubfolder("imu_gap");
  {
    std::ifstream in(dir + "/imu.csv");
    std::ofstream out(scratch + "/imu.csv");
    const double start = 1403252850.0;  // gpst s: 150 s into the drive
    for (std::string line; std::getline(in, line);) {
      const bool sample = !line.empty() && std::isdigit(static_cast<unsigned char>(line[0]));
      if (sample && std::stod(line.substr(0, line.find(','))) >= start && std::stod(line.substr(0, line.find(','))) < start + 3)
        continue;
      out << line << "\n";
    }
  }
  writeFile(scratch + "/solve.yaml", simYaml(dir) + "imu: " + scratch + "/imu.csv\ncluster: " + dir +
                                         "/cluster.yaml\nmode: window\noutput_dir: " + scratch + "/out\n");
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  graph::runSolve(config, warnings);
  EXPECT_EQ(warnings.count(graph::kWarnImuGap), 5u);  // the fused IMU's, and the fusion's per IMU
  const std::string summary = summaryOf(config);
  EXPECT_EQ(summaryNumber(summary, "imu_gaps"), 1.0);
  EXPECT_EQ(summaryNumber(summary, "imu_gap_states"), 5.0);  // 08:27:30-34: intervals touching the gap
  const auto head = scoreAgainstTruth(solutionOf(config), io::readTruthCsv(dir + "/truth.csv"));
  print("sim_drive_a window head (cluster, 3 s IMU gap)", head);
  EXPECT_EQ(head.epochs, 358u);
  EXPECT_GE(head.fixRate, 0.99);  // measured 99.4 % (2 float epochs; 99.7 % with the IMU weights of the whole log)
  EXPECT_EQ(head.wrongFixRate, 0.0);
  EXPECT_LT(head.horizontalRms, 0.0042);  // measured 3.7 mm, as without the gap
}

// An IMU log of another stretch of time: sim_drive_a's starts at 08:25:00, the last of nagoya's
// 301 epochs (08:20:00-08:25:00): 300 epochs outside its span (warned and skipped) and one inside,
// too few to align. Known only at the end of the stream: an error naming the IMU file, and the
// solution.pos that was opened meanwhile is removed (nothing half-written).
TEST(WindowSmoother, ImuLogOfAnotherTimeIsAnErrorAndLeavesNoSolution) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  SLIPGUARD_REQUIRE_SHARED(sim, "sim_drive_a");
  const std::string scratch = testSubfolder("imu_elsewhere");
  writeFile(scratch + "/solve.yaml", nagoyaYaml(nagoya) + "imu: " + sim + "/imu.csv\ncluster: " + sim +
                                         "/cluster.yaml\nmode: window\noutput_dir: " + scratch + "/out\n");
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  try {
    graph::runSolve(config, warnings);
    FAIL() << "an IMU log of another session should be an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("imu.csv"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(scratch + "/out/solution.pos"));
  EXPECT_EQ(warnings.count(graph::kWarnOutsideImuSpan), 300u);
}

}  // namespace
}  // namespace slipguard::test
