// Where a cost rise comes from (graph/cost_attribution.h), on hand-made carrier costs: a wrong
// integer on one satellite raises its own DDs by tens of sigmas, which also sit in the footprint
// of its DD reference; the culprit is the satellite, not the reference, and a rise spread thin
// over many factors names no culprit.
#include "slipguard/graph/cost_attribution.h"

#include <gtest/gtest.h>

namespace slipguard::graph {
namespace {

const gnss::SatId kRef = gnss::SatId::parse("G01"), kWrong = gnss::SatId::parse("G05"), kOther = gnss::SatId::parse("G07");

// Epochs 0..9, DDs G05-G01 and G07-G01 on L1C, each costing `base`; then what `rise` adds.
CarrierCosts costs(double base, double wrongRise, double otherRise) {
  std::map<int, CarrierCosts::EpochCosts> byEpoch;
  for (int k = 0; k < 10; ++k) {
    byEpoch[k][{kWrong, kRef, "L1C"}] = base + wrongRise;
    byEpoch[k][{kOther, kRef, "L1C"}] = base + otherRise;
  }
  return CarrierCosts(byEpoch);
}

TEST(CostAttribution, AWrongIntegerIsPinnedOnItsSatelliteNotItsReference) {
  const CarrierCosts before = costs(0.5, 0, 0), after = costs(0.5, 40.0, 0.05);
  const std::vector<CostFootprint> footprints = {{kRef, "L1C", 0, 9}, {kWrong, "L1C", 0, 9}, {kOther, "L1C", 0, 9}};
  const std::vector<double> allowed(3, allowedCostRise(1.0, 1, 1e-3));
  EXPECT_NEAR(attributedRise(before, after, footprints), 10 * 40.05, 1e-9);
  // The reference's footprint rises the most in total (both DDs), but less per factor.
  const auto culprits = findCulprits(before, after, footprints, allowed);
  ASSERT_EQ(culprits.size(), 1u);
  EXPECT_EQ(culprits[0], 1u);
}

TEST(CostAttribution, ARiseSpreadThinNamesNoCulpritButFailsTheBlock) {
  // 0.3 per factor over 10 epochs: 3.0 per footprint, below one sigma's worth per factor.
  const CarrierCosts before = costs(0.5, 0, 0), after = costs(0.5, 0.3, 0.3);
  const std::vector<CostFootprint> footprints = {{kWrong, "L1C", 0, 9}, {kOther, "L1C", 0, 9}};
  EXPECT_TRUE(findCulprits(before, after, footprints, {0.5, 0.5}).empty());
  std::vector<CheckedDecision> decisions = {{footprints[0], 0.0, 0}, {footprints[1], 0.0, 0}};
  int failing = 0;
  // The block's allowance (half chi-square of 2 dof at 0.5: 0.69) is exceeded, nobody is undone.
  EXPECT_TRUE(decisionsFailingCostCheck(before, after, decisions, 0.5, &failing).empty());
  EXPECT_EQ(failing, 1);
  // A decision of another block with a concentrated rise of its own is undone.
  const CarrierCosts spiky = costs(0.5, 20.0, 0.0);
  decisions[1].block = 1;
  failing = 0;
  const auto undo = decisionsFailingCostCheck(before, spiky, decisions, 1e-3, &failing);
  ASSERT_EQ(undo.size(), 1u);
  EXPECT_EQ(undo[0], 0u);
  EXPECT_EQ(failing, 1);
}

// A merge of a long arc with a short one at a wrong integer: the solve keeps the ambiguity on the
// long side, the short side's 15 epochs rise by 25 each. Over the whole footprint that is 0.37 per
// factor, below one sigma's worth; over its short side 25: the culprit.
TEST(CostAttribution, AWrongMergeShowsOnItsShorterSide) {
  std::map<int, CarrierCosts::EpochCosts> before, after;
  for (int k = 0; k < 1015; ++k) {
    before[k][{kWrong, kRef, "L1C"}] = 0.5;
    after[k][{kWrong, kRef, "L1C"}] = 0.5 + (k >= 1000 ? 25.0 : 0.0);
  }
  const CostFootprint merged{kWrong, "L1C", 0, 1014, 1000}, unsplit{kWrong, "L1C", 0, 1014};
  const std::vector<double> allowed{allowedCostRise(1.0, 1, 1e-3)};
  EXPECT_EQ(findCulprits(CarrierCosts(before), CarrierCosts(after), {merged}, allowed).size(), 1u);
  EXPECT_TRUE(findCulprits(CarrierCosts(before), CarrierCosts(after), {unsplit}, allowed).empty());
}

}  // namespace
}  // namespace slipguard::graph
