// A blockage that leaves few satellites: nagoya_static's rover with only a few GPS satellites
// from epoch 100 to 159, every other satellite of every system gone (their arcs end and start
// again after it). An epoch is fixed when its held DDs pass and determine the position: of more
// than 4 satellites, or of every satellite it may fix, and a 3D sigma within 5 cm
// (batch_smoother.h step 5). Measured: with 5 satellites left every epoch is fixed, the blocked
// ones 4.4 mm / 10.7 mm (h / v RMS) from the surveyed point; with 4 left the blocked epochs are
// float (every DD held, but their sigma is over 5 cm: they are 6.2 cm / 12.5 cm off) and the rest
// fixed; the worst fixed epoch 10.1 mm (in the blockage) and 3.3 mm off. With 3 left, the
// first 100 epochs' float solution is decimetres off (their arcs end at the blockage: 100 s of
// nearly static geometry) and before the float-vs-integer test (ambiguity_fixing.h) they were
// written fixed 0.5 m off: a partial set of 5 DDs whose floats lay 10-18 sigmas from their
// integers passed the ratio test. Now they are float, and only the 141 after the blockage fixed.
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "slipguard/core/frames.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <set>

namespace slipguard::test {
namespace {

struct Blockage {
  io::AccuracyScore all, blocked;
  int satellites = 0;  // the most in the blocked epochs' DDs
  double worstFixed = 0;  // m, horizontal, of any fixed epoch
};

// Solves nagoya with only the first `kept` GPS satellites (with L1C and L2W) in epochs 100-159.
Blockage solveBlocked(const std::string& dir, std::size_t kept) {
  const std::string scratch = testSubfolder("input" + std::to_string(kept));
  gnss::RinexObsReader reader(dir + "/rover.obs");
  std::vector<gnss::ObservationEpoch> epochs;
  gnss::ObservationEpoch e;
  while (reader.next(e)) epochs.push_back(e);
  EXPECT_GT(epochs.size(), 200u);
  std::set<gnss::SatId> keep;
  for (const auto& s : epochs[100].satellites)
    if (s.sat.system == gnss::GnssSystem::Gps && s.find("L1C") && s.find("L2W") && keep.size() < kept) keep.insert(s.sat);
  EXPECT_EQ(keep.size(), kept);
  for (std::size_t k = 100; k < 160; ++k) {
    auto& sats = epochs[k].satellites;
    sats.erase(std::remove_if(sats.begin(), sats.end(), [&](const gnss::SatelliteObservation& s) { return !keep.count(s.sat); }),
               sats.end());
  }
  {
    gnss::RinexObsWriter writer(scratch + "/rover_blocked.obs", reader.header(), "solve_blockage_test");
    for (const auto& x : epochs) writer.write(x);
    writer.close();
  }
  const io::SolveConfig config = solveYaml("rover: " + scratch + "/rover_blocked.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                               "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\n"
                                               "systems: [G, E, C, J]\n",
                                           "solve" + std::to_string(kept));
  const auto solution = solutionOf(config);
  EXPECT_EQ(solution.size(), epochs.size());
  Blockage b;
  const std::vector<io::PosRecord> blocked(solution.begin() + 100, solution.begin() + 160);
  b.all = scoreAgainstPoint(solution, nagoyaRoverTruth());
  b.blocked = scoreAgainstPoint(blocked, nagoyaRoverTruth());
  for (const auto& r : blocked) b.satellites = std::max(b.satellites, r.satellites);
  const Eigen::Vector3d truth = nagoyaRoverTruth();
  for (const auto& r : solution)
    if (r.quality == 1) b.worstFixed = std::max(b.worstFixed, ecefToEnu(r.ecef, truth).head<2>().norm());
  printScore("nagoya, " + std::to_string(b.satellites) + " GPS satellites for 60 s", b.all);
  printScore("  the 60 blocked epochs", b.blocked);
  std::cout << "  worst fixed epoch " << 1e3 * b.worstFixed << " mm\n";
  return b;
}

TEST(SolveBlockage, FiveHeldSatellitesKeepTheFixFewerDoNotAndNothingIsFixedWrong) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const Blockage five = solveBlocked(dir, 7);  // two of the seven are below the 15 deg mask
  EXPECT_EQ(five.satellites, 5);
  EXPECT_DOUBLE_EQ(five.all.fixRate, 1.0);
  EXPECT_NEAR(five.blocked.horizontalRms, 0.0044, 0.001);
  EXPECT_NEAR(five.blocked.verticalRms, 0.0107, 0.002);
  EXPECT_LT(five.worstFixed, 0.012);  // measured 10.1 mm (in the blockage)
  const Blockage four = solveBlocked(dir, 6);
  EXPECT_EQ(four.satellites, 4);
  EXPECT_DOUBLE_EQ(four.blocked.fixRate, 0.0);
  EXPECT_NEAR(four.all.fixRate, 241.0 / 301.0, 1e-9);
  EXPECT_GT(four.blocked.horizontalRms, 0.05);  // what a fix there would have promised at mm
  EXPECT_LT(four.worstFixed, 0.006);  // measured 3.3 mm
  const Blockage three = solveBlocked(dir, 5);
  EXPECT_EQ(three.satellites, 3);
  EXPECT_NEAR(three.all.fixRate, 141.0 / 301.0, 1e-9);
  EXPECT_LT(three.worstFixed, 0.006);
}

}  // namespace
}  // namespace slipguard::test
