// Validation of arc jumps on given floats and covariances: well-determined jumps get their
// integers, a poorly determined one stays float, an epoch whose jumps do not fit their integers
// stays float as a whole, and a tunnel cluster (every arc of a group breaking at one epoch) is
// resolved in its differences with the pivot's common shift rounded.
#include "slipguard/graph/arc_jumps.h"

#include <gtest/gtest.h>

namespace slipguard::graph {
namespace {

CarrierSingleDifference carrier(const std::string& sat, const std::string& code, bool lli = false) {
  CarrierSingleDifference c;
  c.sat = gnss::SatId::parse(sat);
  c.band = code[1];
  c.code = c.baseCode = code;
  c.wavelength = 0.19;
  c.lossOfLock = lli;
  return c;
}

// Arcs: `sats` tracked at epochs 0-9, each breaking (LLI) at epoch `breakAt` (one per satellite).
AmbiguityArcs arcsBreakingAt(const std::vector<std::string>& sats, int breakAt, std::vector<ArcJump>& jumps) {
  AmbiguityArcs arcs(1.5);
  const GpsTime t0(1400000000, 0.0);
  std::map<std::string, int> before;
  for (int k = 0; k < 10; ++k)
    for (const auto& s : sats) {
      const int id = arcs.observe(carrier(s, "L1C", k == breakAt), k, t0 + k);
      if (k == breakAt) jumps.push_back(ArcJump{before.at(s), id, 0, 0, std::nullopt});
      before[s] = id;
    }
  return arcs;
}

const std::map<char, std::vector<char>> kBands{{'G', {'1', '2'}}};
const gnss::AmbiguityResolutionOptions kOptions{3.0, 0.999, 1};

TEST(ArcJumps, WellDeterminedJumpsGetTheirIntegers) {
  std::vector<ArcJump> jumps;
  const AmbiguityArcs arcs = arcsBreakingAt({"G01", "G02"}, 5, jumps);
  jumps[0].floatCycles = 3.01, jumps[1].floatCycles = -0.02;
  Eigen::MatrixXd C = Eigen::MatrixXd::Identity(2, 2) * 0.02 * 0.02;
  for (std::size_t i = 0; i < 2; ++i) jumps[i].sigma = 0.02;
  const ArcJumpValidation v = resolveArcJumps(jumps, C, arcs, kBands, kOptions, 0.25, 1e-3, 0.0);
  EXPECT_EQ(v.validated, 2);
  ASSERT_TRUE(jumps[0].integer && jumps[1].integer);
  EXPECT_EQ(*jumps[0].integer, 3);
  EXPECT_EQ(*jumps[1].integer, 0);
}

TEST(ArcJumps, PoorlyDeterminedJumpStaysFloat) {
  std::vector<ArcJump> jumps;
  const AmbiguityArcs arcs = arcsBreakingAt({"G01"}, 5, jumps);
  jumps[0].floatCycles = 2.4, jumps[0].sigma = 0.4;
  const ArcJumpValidation v = resolveArcJumps(jumps, Eigen::MatrixXd::Constant(1, 1, 0.16), arcs, kBands, kOptions, 0.25, 1e-3, 0.0);
  EXPECT_EQ(v.tested, 0);
  EXPECT_FALSE(jumps[0].integer);
}

TEST(ArcJumps, AnEpochThatDoesNotFitItsIntegersStaysFloat) {
  // 0.1 cycles off with sigma 0.02: the ratio test passes (the nearest integer is far the best),
  // the model test does not (25 sigma^2 against 10.8); with a 0.05-cycle floor it fits.
  std::vector<ArcJump> jumps;
  const AmbiguityArcs arcs = arcsBreakingAt({"G01"}, 5, jumps);
  jumps[0].floatCycles = 7.1, jumps[0].sigma = 0.02;
  const Eigen::MatrixXd C = Eigen::MatrixXd::Constant(1, 1, 0.02 * 0.02);
  ArcJumpValidation v = resolveArcJumps(jumps, C, arcs, kBands, kOptions, 0.25, 1e-3, 0.0);
  EXPECT_EQ(v.epochsFailingModelTest, 1);
  EXPECT_FALSE(jumps[0].integer);
  v = resolveArcJumps(jumps, C, arcs, kBands, kOptions, 0.25, 1e-3, 0.05);
  EXPECT_EQ(v.epochsFailingModelTest, 0);
  ASSERT_TRUE(jumps[0].integer);
  EXPECT_EQ(*jumps[0].integer, 7);
}

TEST(ArcJumps, TunnelClusterResolvedInItsDifferences) {
  // Three satellites all break at epoch 5: a common shift of 40 cycles sigma, differences 0.02.
  std::vector<ArcJump> jumps;
  const AmbiguityArcs arcs = arcsBreakingAt({"G01", "G02", "G03"}, 5, jumps);
  const double common = 0.3;  // the priors' estimate of the common shift is this far off
  const double truth[3] = {120, -45, 7};
  Eigen::MatrixXd C = Eigen::MatrixXd::Constant(3, 3, 40.0 * 40.0) + Eigen::MatrixXd::Identity(3, 3) * 0.02 * 0.02;
  for (std::size_t i = 0; i < 3; ++i) {
    jumps[i].floatCycles = truth[i] + common + 0.01 * static_cast<double>(i);
    jumps[i].sigma = std::sqrt(C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
  }
  const ArcJumpValidation v = resolveArcJumps(jumps, C, arcs, kBands, kOptions, 0.25, 1e-3, 0.02);
  EXPECT_EQ(v.tested, 3);     // the two differences to the pivot, and the pivot
  EXPECT_EQ(v.validated, 3);  // and the pivot
  int pivots = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(jumps[i].integer) << i;
    EXPECT_EQ(*jumps[i].integer, static_cast<long long>(truth[i])) << i;  // the common shift rounds right here
    pivots += jumps[i].commonShift;
  }
  EXPECT_EQ(pivots, 1);
}

}  // namespace
}  // namespace slipguard::graph
