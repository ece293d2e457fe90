// Ambiguity arcs open at the first observation, at a loss-of-lock indicator and after a gap,
// keep one arc per satellite and signal pair, and follow the slip stage's links.
#include "slipguard/graph/ambiguity_arc.h"

#include <gtest/gtest.h>

namespace slipguard::graph {
namespace {

CarrierSingleDifference carrier(const std::string& sat, const std::string& code, double phase, double codeM,
                                bool lli = false) {
  CarrierSingleDifference c;
  c.sat = gnss::SatId::parse(sat);
  c.band = code[1];
  c.code = c.baseCode = code;
  c.wavelength = 0.19;
  c.phaseCycles = phase;
  c.codeMetres = codeM;
  c.lossOfLock = lli;
  return c;
}

TEST(AmbiguityArcs, HalfCycleFlagStartsAFloatArcAndItsClearingAnIntegerOne) {
  AmbiguityArcs arcs(1.5);
  const GpsTime t0(1400000000, 0.0);
  auto flagged = [](CarrierSingleDifference c, bool half) {
    c.halfCycle = half;
    return c;
  };
  const int a = arcs.observe(carrier("G05", "L1C", 100.0, 19.0), 0, t0);
  const int b = arcs.observe(flagged(carrier("G05", "L1C", 101.0, 19.2), true), 1, t0 + 1.0);
  EXPECT_EQ(arcs.observe(flagged(carrier("G05", "L1C", 102.0, 19.4), true), 2, t0 + 2.0), b);
  const int c = arcs.observe(carrier("G05", "L1C", 103.5, 19.6), 3, t0 + 3.0);
  EXPECT_EQ(arcs.observe(carrier("G05", "L1C", 104.5, 19.8), 4, t0 + 4.0), c);
  ASSERT_EQ(arcs.size(), 3u);
  EXPECT_NE(a, b);
  EXPECT_EQ(arcs[b].start, ArcStart::HalfCycle);
  EXPECT_TRUE(arcs[b].floatOnly);
  EXPECT_EQ(arcs[c].start, ArcStart::HalfCycle);
  EXPECT_FALSE(arcs[c].floatOnly);
  EXPECT_EQ(arcs[c].previous, b);
  // A slip stage's Continue does not carry an arc across the flag's change.
  CarrierSingleDifference cont = flagged(carrier("G05", "L1C", 105.5, 20.0), true);
  cont.link = ArcLink::Continue;
  const int d = arcs.observe(cont, 5, t0 + 5.0);
  EXPECT_NE(d, c);
  EXPECT_TRUE(arcs[d].floatOnly);
  // An arc flagged from its first observation is float-only too.
  const int e = arcs.observe(flagged(carrier("G07", "L1C", 5.0, 1.0), true), 5, t0 + 5.0);
  EXPECT_EQ(arcs[e].start, ArcStart::First);
  EXPECT_TRUE(arcs[e].floatOnly);
}

TEST(AmbiguityArcs, OpensAtFirstLliAndGap) {
  AmbiguityArcs arcs(1.5);
  const GpsTime t0(1400000000, 0.0);
  const int a = arcs.observe(carrier("G05", "L1C", 100.0, 0.19 * 90.0), 0, t0);
  EXPECT_EQ(arcs.observe(carrier("G05", "L1C", 101.0, 0.19 * 91.0), 1, t0 + 1.0), a);
  const int l2 = arcs.observe(carrier("G05", "L2W", 5.0, 0.0), 1, t0 + 1.0);
  EXPECT_NE(l2, a);  // another signal, another arc
  const int lli = arcs.observe(carrier("G05", "L1C", 102.0, 0.0, true), 2, t0 + 2.0);
  EXPECT_NE(lli, a);
  EXPECT_EQ(arcs[lli].start, ArcStart::LossOfLock);
  // Not observed at epoch 3: a gap at epoch 4.
  const int gap = arcs.observe(carrier("G05", "L1C", 104.0, 0.0), 4, t0 + 4.0);
  EXPECT_NE(gap, lli);
  EXPECT_EQ(arcs[gap].start, ArcStart::Gap);
  // Consecutive epoch indices but too far apart in time (epochs dropped): a gap too.
  const int late = arcs.observe(carrier("G05", "L1C", 110.0, 0.0), 5, t0 + 10.0);
  EXPECT_EQ(arcs[late].start, ArcStart::Gap);
  EXPECT_EQ(arcs.size(), 5u);
  EXPECT_EQ(arcs[a].epochs, 2);
  EXPECT_EQ(arcs[a].firstEpoch, 0);
  EXPECT_EQ(arcs[a].lastEpoch, 1);
  // Initial value: mean of phase - code / lambda = 10 cycles.
  EXPECT_NEAR(arcs[a].initialValue(), 10.0, 1e-12);
  EXPECT_STREQ(toString(arcs[a].start), "first");
  EXPECT_EQ(arcs[a].group(), "GL1C/L1C");
}

TEST(AmbiguityArcs, TheSlipStagesLinkOverridesFlagsAndGaps) {
  AmbiguityArcs arcs(1.5);
  const GpsTime t0(1400000000, 0.0);
  const int a = arcs.observe(carrier("E11", "L1C", 0, 0.0), 0, t0);
  // Break: a new arc even though nothing flagged it, linked to the one before.
  CarrierSingleDifference c = carrier("E11", "L1C", 1, 0.0);
  c.link = ArcLink::Break;
  const int b = arcs.observe(c, 1, t0 + 1.0);
  EXPECT_NE(b, a);
  EXPECT_EQ(arcs[b].start, ArcStart::Split);
  EXPECT_EQ(arcs[b].previous, a);
  EXPECT_EQ(arcs[a].previous, -1);
  // Continue: the arc goes on through a loss of lock and a gap of two epochs.
  c = carrier("E11", "L1C", 2, 0.0, true);
  c.link = ArcLink::Continue;
  EXPECT_EQ(arcs.observe(c, 2, t0 + 2.0), b);
  c.lossOfLock = false;
  EXPECT_EQ(arcs.observe(c, 5, t0 + 5.0), b);
  EXPECT_EQ(arcs[b].epochs, 3);
  // A pre-screen flag starts an arc that names its detector.
  c = carrier("E11", "L1C", 6, 0.0);
  c.preScreen = PreScreenFlag{"geometry_free", 0.05, 0.02};
  const int g = arcs.observe(c, 6, t0 + 6.0);
  EXPECT_EQ(arcs[g].start, ArcStart::PreScreen);
  ASSERT_TRUE(arcs[g].preScreen);
  EXPECT_EQ(arcs[g].preScreen->detector, "geometry_free");
  EXPECT_DOUBLE_EQ(arcs[g].preScreen->statistic, 0.05);
  EXPECT_EQ(arcs[g].previous, b);
}

}  // namespace
}  // namespace slipguard::graph
