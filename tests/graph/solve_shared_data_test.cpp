// The batch smoother on real and independently simulated data, scored against truth (or, where
// there is none, against itself with another set of ambiguities). RTKLIB's figures on the same
// files are in each data set's SOURCE.txt and the README.
#include "rtklib_reference.h"
#include "solve_test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/truth_file.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>

namespace slipguard::test {
namespace {

// nagoya_static processed as kinematic (a state per epoch, white-noise acceleration between):
// RTKLIB fixes 100 % at about 1 mm. Measured here: 1.3 mm / 1.8 mm (G+E+C+J L1+L2) and
// 2.3 mm / 3.8 mm (GPS L1 only); the issue asks for <= 3 mm / <= 6 mm.
TEST(SolveSharedData, NagoyaStaticAllSystemsDualFrequency) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  graph::SolveRunReport report;
  const auto config = solveYaml(nagoyaYaml(dir, "[G, E, C, J]", 2), "gecj", &report);
  const auto s = scoreAgainstPoint(solutionOf(config), nagoyaRoverTruth());
  printScore("nagoya G+E+C+J L1+L2", s);
  EXPECT_EQ(s.epochs, 301u);
  EXPECT_DOUBLE_EQ(s.fixRate, 1.0);
  EXPECT_LT(s.horizontalRms, 0.0020);
  EXPECT_LT(s.verticalRms, 0.0030);
  EXPECT_EQ(s.wrongFixRate, 0.0);
  EXPECT_TRUE(report.converged);
  EXPECT_EQ(report.fixedAmbiguities, report.ddAmbiguities);
}

TEST(SolveSharedData, NagoyaStaticGpsL1Only) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const auto config = solveYaml(nagoyaYaml(dir, "[G]", 1), "gpsl1");
  const auto s = scoreAgainstPoint(solutionOf(config), nagoyaRoverTruth());
  printScore("nagoya GPS L1", s);
  EXPECT_EQ(s.epochs, 301u);
  EXPECT_DOUBLE_EQ(s.fixRate, 1.0);
  EXPECT_LT(s.horizontalRms, 0.0030);
  EXPECT_LT(s.verticalRms, 0.0050);
}

// geonet_0759_3040: GPS L1/L2, 30 s, 3.3 km. Truth: the rover antenna position of SOURCE.txt's
// scoring note.
std::string geonetYaml(const std::string& dir) {
  return "rover: " + dir + "/07590920.05o\nbase: " + dir + "/30400920.05o\nnav: [" + dir +
         "/07590920.05n]\nbase_position_ecef: [-3978242.4348, 3382841.1715, 3649902.7667]\nsystems: [G]\n";
}

const Eigen::Vector3d kGeonetRoverTruth(-3976219.6636, 3382372.5411, 3652513.0541);

struct FixedEpochs {
  std::size_t fixed = 0;
  double worstFixedError = 0;  // m, 3D vs truth
};

// The fixed epochs of `solution` and the worst of them against `truth` (printed under `name`).
FixedEpochs fixedEpochsOf(const std::string& name, const std::vector<io::PosRecord>& solution, const Eigen::Vector3d& truth) {
  FixedEpochs f;
  for (const auto& r : solution)
    if (r.quality == 1) f.worstFixedError = std::max(f.worstFixedError, (r.ecef - truth).norm()), ++f.fixed;
  std::cout << name << ": " << f.fixed << " fixed of " << solution.size() << ", worst fixed 3D error "
            << f.worstFixedError * 1e3 << " mm\n";
  return f;
}

// Processed as kinematic, the last six epochs (00:57:00-00:59:30) are float, and rightly: G19 sets
// through the 15 deg mask after 00:56:30 and leaves G07 G11 G20 G24 G28, which lie almost on a
// cone (VDOP ~31, NDOP ~12). Every ambiguity there is fixed and held (5 satellites, more than
// min_fixed_per_epoch), but the fixed carriers still leave a 3D sigma of 0.15-0.24 m
// (> max_fixed_sigma_m), and the positions are 45-123 mm off the truth: calling them fixed would
// break the 3 cm bound. RTKLIB fixes 00:57:00 about 9 cm high and gives no solution after it.
TEST(SolveSharedData, GeonetFixesAndNoFixIsOffByMoreThan3cm) {
  SLIPGUARD_REQUIRE_SHARED(dir, "geonet_0759_3040");
  const auto config = solveYaml(geonetYaml(dir), "geonet");
  const auto solution = solutionOf(config);
  const auto s = scoreAgainstPoint(solution, kGeonetRoverTruth);
  printScore("geonet", s);
  const FixedEpochs f = fixedEpochsOf("geonet", solution, kGeonetRoverTruth);
  EXPECT_EQ(solution.size(), 120u);
  EXPECT_GE(f.fixed, 114u);
  EXPECT_LT(f.worstFixedError, 0.030);
  for (const auto& r : solution) {
    if (r.quality == 1) continue;
    EXPECT_EQ(r.satellites, 5) << "a float epoch that is not one of the five-satellite tail";
    EXPECT_GT(std::hypot(r.sdn, r.sde, r.sdu), 0.05) << "a float epoch the position sigma does not explain";
  }
}

// The same files with what is true of them: the rover stands still (SOURCE.txt). A white-noise
// acceleration of 1e-14 m^2/s^3 lets it wander about 1 cm in the hour, enough to carry the
// well-determined position through the five-satellite tail: 120 of 120 fixed, worst 8.3 mm
// (the same integers as the kinematic solve). Much stiffer (1e-18) Ceres stops the fixed stage at
// 3.5x the cost and ~18 mm off (ill-conditioned), so this is not "as small as possible".
TEST(SolveSharedData, GeonetAsStaticRoverFixesEveryEpochWithin1cm) {
  SLIPGUARD_REQUIRE_SHARED(dir, "geonet_0759_3040");
  const auto config =
      solveYaml(geonetYaml(dir) + "motion_q_horizontal: 1.0e-14\nmotion_q_vertical: 1.0e-14\n", "geonet_static");
  const auto solution = solutionOf(config);
  const FixedEpochs f = fixedEpochsOf("geonet static", solution, kGeonetRoverTruth);
  EXPECT_EQ(solution.size(), 120u);
  EXPECT_EQ(f.fixed, 120u);
  EXPECT_LT(f.worstFixedError, 0.010);
}

// The same files kinematic with a 10 deg mask, the usual one for geodetic stations (both are
// choke rings, TRM29659.00; the elevation-dependent weights keep the low satellites weak): the
// satellites rising between 10 and 15 deg break the cone of the five-satellite tail, and every
// epoch is fixed. Measured 120 of 120, worst 26.8 mm (00:09:30, as with 15 deg); RTKLIB forward
// with the same mask on the same files, same run: 114 of 120, worst 31.5 mm.
TEST(SolveSharedData, GeonetWithTenDegreeMaskFixesEveryEpochWithin3cm) {
  SLIPGUARD_REQUIRE_SHARED(dir, "geonet_0759_3040");
  const auto solution = solutionOf(solveYaml(geonetYaml(dir) + "elevation_mask_deg: 10\n", "geonet_mask10"));
  const FixedEpochs f = fixedEpochsOf("geonet mask 10", solution, kGeonetRoverTruth);
  EXPECT_EQ(solution.size(), 120u);
  EXPECT_EQ(f.fixed, 120u);
  EXPECT_LT(f.worstFixedError, 0.028);
  if (haveRnx2rtkp()) {
    const Eigen::Vector3d base(-3978242.4348, 3382841.1715, 3649902.7667);
    const auto rtklib = runRtklib(testSubfolder("geonet_rtklib10"), "forward", 1, 2, base, dir + "/07590920.05o",
                                  dir + "/30400920.05o", dir + "/07590920.05n", 10);
    const FixedEpochs r = fixedEpochsOf("geonet mask 10, RTKLIB forward", rtklib, kGeonetRoverTruth);
    EXPECT_GT(f.fixed, r.fixed);
    EXPECT_LT(f.worstFixedError, r.worstFixedError);
  }
}

// sept_3034: a moving rover, 5.3 km, mixed receivers, no truth. RTKLIB: 23 % fixed forward,
// 39 % combined. Two solutions with different ambiguity sets (L1+L2 and L1 only) must agree
// where both are fixed.
TEST(SolveSharedData, Sept3034FixesMoreThanRtklibAndL1AgreesWithL1L2) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sept_3034");
  const std::string yaml = "rover: " + dir + "/SEPT265G.21O\nbase: " + dir + "/3034265G.21O\nnav: [" + dir +
                           "/SEPT2650.21P]\nbase_position_ecef: [-3959400.631, 3385704.533, 3667523.111]\n"
                           "systems: [G, E, J]\n";
  const auto dual = solutionOf(solveYaml(yaml + "frequencies: 2\n", "dual"));
  const auto single = solutionOf(solveYaml(yaml + "frequencies: 1\n", "single"));
  std::map<std::int64_t, const io::PosRecord*> byTime;
  for (const auto& r : single) byTime[r.time.wholeSeconds()] = &r;
  std::size_t fixedDual = 0, both = 0;
  double worst = 0;
  for (const auto& r : dual) {
    if (r.quality != 1) continue;
    ++fixedDual;
    const auto it = byTime.find(r.time.wholeSeconds());
    if (it == byTime.end() || it->second->quality != 1) continue;
    ++both;
    worst = std::max(worst, (r.ecef - it->second->ecef).norm());
  }
  std::cout << "sept_3034: L1+L2 fixed " << fixedDual << " of " << dual.size() << "; both fixed " << both
            << ", worst difference " << worst * 1e3 << " mm\n";
  EXPECT_GT(static_cast<double>(fixedDual) / dual.size(), 0.39);  // RTKLIB combined, SOURCE.txt
  if (haveRnx2rtkp()) {
    // The same files through rnx2rtkp here (G+R+E+C as in SOURCE.txt's best RTKLIB run).
    const Eigen::Vector3d base(-3959400.631, 3385704.533, 3667523.111);
    const std::string out = testSubfolder("rtklib");
    const auto rtklib = runRtklib(out, "combined", 1 + 4 + 8 + 32, 2, base, dir + "/SEPT265G.21O",
                                  dir + "/3034265G.21O", dir + "/SEPT2650.21P");
    std::cout << "sept_3034: RTKLIB combined fixes " << 100.0 * fixRate(rtklib) << " % of " << rtklib.size() << "\n";
    EXPECT_GT(static_cast<double>(fixedDual) / dual.size(), fixRate(rtklib) + 0.3);
    // Where RTKLIB is fixed too, a third, independent ambiguity set.
    std::map<std::int64_t, const io::PosRecord*> ours;
    for (const auto& r : dual) ours[r.time.wholeSeconds()] = &r;
    double worstRtklib = 0;
    std::size_t common = 0, over4cm = 0;
    for (const auto& r : rtklib) {
      const auto it = ours.find(static_cast<std::int64_t>(std::llround(r.time.toSeconds())));
      if (r.quality != 1 || it == ours.end() || it->second->quality != 1) continue;
      ++common;
      const double d = (r.ecef - it->second->ecef).norm();
      worstRtklib = std::max(worstRtklib, d);
      over4cm += d > 0.04;
    }
    std::cout << "sept_3034: fixed by both RTKLIB combined and slipguard: " << common << ", worst difference "
              << worstRtklib * 1e3 << " mm, " << over4cm << " over 4 cm\n";
    // Measured: 140 epochs, 1-3 cm apart in height; one epoch (06:32:49) 7.5 cm, where G14's L1
    // carrier steps by a half cycle (slips.csv: half_cycle, kept float) and then slips with LLI.
    // Our L1-only and L1+L2 solutions agree there within 17 mm: RTKLIB is the odd one.
    EXPECT_GE(common, 130u);
    EXPECT_LE(over4cm, 1u);
    EXPECT_LT(worstRtklib, 0.09);
  }
  EXPECT_GE(fixedDual, 350u);
  EXPECT_GE(both, 340u);
  EXPECT_LT(worst, 0.030);
}

// sim_drive_a GNSS-only: slips handled only by LLI, gaps and the robust losses. RTKLIB: 68 %
// fixed with 7 % wrong fixes (fix-and-hold 67 %, 5 %).
TEST(SolveSharedData, SimDriveGnssOnly) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const auto config = solveYaml("rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                    "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n",
                                "sim");
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  const auto s = scoreAgainstTruth(solutionOf(config), truth);
  printScore("sim_drive_a", s);
  if (haveRnx2rtkp()) {
    const Eigen::Vector3d base(-3817681.1213, 3562839.4311, 3650159.1593);  // base header
    for (const std::string soltype : {"forward", "combined"}) {
      const auto r = scoreAgainstTruth(runRtklib(config.outputDir, soltype, 1 + 8 + 32, 2, base, dir + "/rover.obs",
                                                 dir + "/base.obs", dir + "/brdc.nav"),
                                       truth);
      printScore("sim_drive_a RTKLIB " + soltype, r);
      EXPECT_GT(s.fixRate, r.fixRate + 0.2);
      EXPECT_LE(s.wrongFixRate, r.wrongFixRate);
      EXPECT_LT(s.horizontalRms, r.horizontalRms);
    }
  }
  EXPECT_GE(s.epochs, 350u);
  EXPECT_GE(s.fixRate, 0.97);
  EXPECT_LE(s.wrongFixRate, 0.01);
  EXPECT_LT(s.horizontalRms, 0.006);
}

}  // namespace
}  // namespace slipguard::test
