// The slip stage on real data with slips injected at test time (`slipguard inject-slips`: integer
// jumps of the rover's carriers, LLI untouched) and on sim_drive_a's own slips, scored against
// the truth of what was injected. Only slips on carriers the solve uses are counted (a
// satellite below the mask, or GLONASS, cannot be detected: slipScoreOf).
#include "solve_test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"

#include <gtest/gtest.h>

#include <iostream>
#include <map>

namespace slipguard::test {
namespace {

void print(const std::string& name, const io::AccuracyScore& a, const io::SlipScore& s) {
  std::cout << name << ": fix " << 100.0 * a.fixRate << " %, wrong " << 100.0 * a.wrongFixRate << " %, h rms "
            << 1e3 * a.horizontalRms << " mm, v rms " << 1e3 * a.verticalRms << " mm; slips " << describe(s) << "\n";
}

// `slipguard inject-slips` into `dir`; returns the truth file.
std::string injectSlips(const std::string& in, const std::string& out, const std::string& options) {
  std::string log;
  const std::string truth = out + ".truth.csv";
  EXPECT_EQ(runCommand(slipguardBinary() + " --quiet inject-slips " + in + " " + out + " " + options + " --truth-out " + truth, &log), 0)
      << log;
  return truth;
}

const Eigen::Vector3d kNagoyaRover = geodeticToEcef(
    {35.13469901 * constants::kDegToRad, 136.97757549 * constants::kDegToRad, 104.8626});

// Issue 10: nagoya_static with 40 slips of 1-10 cycles, one or all carriers of a satellite,
// several seeds, none flagged: every slip detected, >= 95 % repaired exactly, no wrong fix, fix
// rate >= 99 %, accuracy as without slips (1.3 mm / 1.8 mm, solve_shared_data_test).
// Measured (seeds 1, 2, 3): every counted slip detected and repaired exactly, 100 % fixed,
// 1.3 / 1.8 mm; false alarms (every alarm that was no slip) 8 / 13 / 11, all rejected by the jump
// test (a pre-screen's flag on a carrier of a slipped satellite that did not slip): no new arc.
TEST(SolveSlips, NagoyaFortyInjectedSlipsAreRepairedExactly) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::map<int, std::size_t> measuredFalseAlarms = {{1, 8}, {2, 13}, {3, 11}};
  for (int seed : {1, 2, 3}) {
    const std::string out = testSubfolder("seed" + std::to_string(seed));
    const std::string truth = injectSlips(dir + "/rover.obs", out + "/rover.obs",
                                          "--random 40 --seed " + std::to_string(seed) + " --both-bands-probability 0.3");
    const auto config = solveYaml("rover: " + out + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                      "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\n"
                                      "systems: [G, E, C, J]\n",
                                  "solve" + std::to_string(seed));
    const auto a = scoreAgainstPoint(solutionOf(config), kNagoyaRover);
    const auto s = slipScoreOf(config, truth);
    print("nagoya, 40 injected slips, seed " + std::to_string(seed), a, s);
    EXPECT_GE(s.injected, 20u) << "too few slips on used carriers to measure";
    EXPECT_EQ(s.detected, s.injected);
    EXPECT_GE(s.repairedExact, static_cast<std::size_t>(std::ceil(0.95 * s.injected)));
    EXPECT_EQ(s.falseAlarms, measuredFalseAlarms.at(seed));
    EXPECT_EQ(s.falseNewArcs + s.falseRepairs, 0u);
    EXPECT_GE(a.fixRate, 0.99);
    EXPECT_EQ(a.wrongFixRate, 0.0);
    EXPECT_LT(a.horizontalRms, 0.0020);
    EXPECT_LT(a.verticalRms, 0.0030);
  }
}

// Issue 10: geonet_0759_3040 (30 s epochs, GPS L1/L2; no IMU: the residual steps and the
// pre-screens carry it) with 15 injected slips: all detected, >= 90 % repaired exactly, fix
// rate >= 95 %. Without slips: 114 of 120 fixed (95 %).
TEST(SolveSlips, GeonetFifteenInjectedSlipsAtThirtySeconds) {
  SLIPGUARD_REQUIRE_SHARED(dir, "geonet_0759_3040");
  const std::string out = testSubfolder("inject");
  const std::string truth = injectSlips(dir + "/07590920.05o", out + "/rover.obs", "--random 15 --seed 7 --both-bands-probability 0.3");
  const auto config = solveYaml("rover: " + out + "/rover.obs\nbase: " + dir + "/30400920.05o\nnav: [" + dir +
                                    "/07590920.05n]\nbase_position_ecef: [-3978242.4348, 3382841.1715, 3649902.7667]\n"
                                    "systems: [G]\n",
                                "solve");
  const auto a = scoreAgainstPoint(solutionOf(config), Eigen::Vector3d(-3976219.6636, 3382372.5411, 3652513.0541));
  const auto s = slipScoreOf(config, truth);
  print("geonet, 15 injected slips", a, s);
  EXPECT_GE(s.injected, 10u);
  EXPECT_EQ(s.detected, s.injected);
  EXPECT_GE(s.repairedExact, static_cast<std::size_t>(std::ceil(0.90 * s.injected)));
  EXPECT_GE(a.fixRate, 0.95);
  EXPECT_EQ(a.wrongFixRate, 0.0);
}

// Issue 10: sim_drive_a with the cluster: >= 98 % of its injected slips detected, >= 90 %
// repaired exactly, false alarms <= 0.1 % of carrier observations, fix rate >= 97 % with <= 0.5 %
// wrong; its re-acquisitions after the 2 s outage repaired exactly.
TEST(SolveSlips, SimDriveClusterDetectsAndRepairsItsSlipsAndReacquisitions) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const auto config = solveYaml("rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                    "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\nimu: " + dir + "/imu.csv\ncluster: " + dir +
                                    "/cluster.yaml\n",
                                "cluster");
  const auto a = scoreAgainstTruth(solutionOf(config), io::readTruthCsv(dir + "/truth.csv"));
  const auto s = slipScoreOf(config, dir + "/slips_truth.csv", dir + "/rover.obs");
  print("sim_drive_a cluster", a, s);
  std::size_t carriers = 0;
  {
    std::istringstream residuals(readFile(config.outputDir + "/residuals.csv"));
    std::string line;
    while (std::getline(residuals, line)) carriers += line.find(",carrier,") != std::string::npos;
  }
  for (int c = 0; c < 6; ++c)
    std::cout << "  re-acquired after outage " << io::kOutageClasses[c] << " s: " << s.byOutage[c].reacquired << ", detected "
              << s.byOutage[c].detected << ", repaired exactly " << s.byOutage[c].repairedExact << "\n";
  EXPECT_EQ(s.injected, 32u);
  EXPECT_EQ(s.detected, s.injected);
  EXPECT_EQ(s.repairedExact, s.injected);
  // Measured 18 false alarms, all rejected: none that cost an arc or put a slip into clean data.
  EXPECT_LE(static_cast<double>(s.falseNewArcs + s.falseRepairs), 0.001 * carriers) << carriers << " carrier DDs";
  EXPECT_EQ(s.falseNewArcs + s.falseRepairs, 0u);
  EXPECT_EQ(s.falseAlarms, 18u);
  EXPECT_DOUBLE_EQ(a.fixRate, 1.0);
  EXPECT_EQ(a.wrongFixRate, 0.0);
  const io::ReacquisitionScore& twoSeconds = s.byOutage[1];  // the 2 s outage
  EXPECT_GE(twoSeconds.reacquired, 50u);
  EXPECT_EQ(twoSeconds.repairedExact, twoSeconds.reacquired);
  // The 8 s tunnel too, and the satellites re-acquired after longer own outages.
  EXPECT_EQ(s.byOutage[3].repairedExact, s.byOutage[3].reacquired);
  EXPECT_EQ(s.byOutage[5].repairedExact, s.byOutage[5].reacquired);
}

}  // namespace
}  // namespace slipguard::test
