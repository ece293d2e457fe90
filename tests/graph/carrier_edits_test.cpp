// A repair shifts a satellite's SD carrier and every carrier DD it is in (as the satellite: the
// DD moves with it; as the reference: every DD of the set moves against it); links are set on
// the carrier of the named signal only.
#include "slipguard/graph/carrier_edits.h"

#include <gtest/gtest.h>

namespace slipguard::graph {
namespace {

Session twoEpochs() {
  Session s;
  for (int k = 0; k < 2; ++k) {
    SessionEpoch e;
    for (const char* sat : {"G01", "G02", "G03"}) {
      CarrierSingleDifference c;
      c.sat = gnss::SatId::parse(sat);
      c.code = c.baseCode = "L1C";
      c.phaseCycles = 100.0;
      e.carriers.push_back(c);
    }
    gnss::DoubleDifferenceSet set;
    set.observable = gnss::DdObservable::Carrier;
    set.code = set.baseCode = "L1C";
    set.wavelength = 0.2;
    set.reference = gnss::SatId::parse("G01");
    set.sats = {gnss::SatId::parse("G02"), gnss::SatId::parse("G03")};
    set.wavelengths = {0.2, 0.2};
    set.values = Eigen::Vector2d(10.0, 20.0);
    set.metres = set.values * set.wavelength;
    set.covariance = (Eigen::Matrix2d() << 2.0, 1.0, 1.0, 3.0).finished();
    set.covarianceMetres = set.covariance * 0.04;
    set.slipFlag = {false, true};
    e.sets.push_back(set);
    s.epochs.push_back(e);
  }
  return s;
}

TEST(CarrierEdits, ShiftMovesTheSatellitesDdAndTheReferencesAgainstIt) {
  Session s = twoEpochs();
  shiftCarrier(s, gnss::SatId::parse("G02"), "L1C", 1, 1, -3.0);
  EXPECT_DOUBLE_EQ(s.epochs[0].sets[0].values(0), 10.0);  // epoch 0 untouched
  EXPECT_DOUBLE_EQ(s.epochs[1].sets[0].values(0), 7.0);
  EXPECT_DOUBLE_EQ(s.epochs[1].sets[0].metres(0), 7.0 * 0.2);
  EXPECT_DOUBLE_EQ(s.epochs[1].sets[0].values(1), 20.0);
  EXPECT_DOUBLE_EQ(s.epochs[1].carriers[1].phaseCycles, 97.0);
  shiftCarrier(s, gnss::SatId::parse("G01"), "L1C", 0, 1, 2.0);  // the reference
  EXPECT_DOUBLE_EQ(s.epochs[0].sets[0].values(0), 8.0);
  EXPECT_DOUBLE_EQ(s.epochs[0].sets[0].values(1), 18.0);
  EXPECT_DOUBLE_EQ(s.epochs[1].sets[0].values(0), 5.0);
  EXPECT_DOUBLE_EQ(s.epochs[0].carriers[0].phaseCycles, 102.0);
  shiftCarrier(s, gnss::SatId::parse("G02"), "L2W", 0, 1, 5.0);  // another signal: nothing
  EXPECT_DOUBLE_EQ(s.epochs[0].sets[0].values(0), 8.0);
}

TEST(CarrierEdits, LinksTheNamedCarrierOnly) {
  Session s = twoEpochs();
  EXPECT_TRUE(setArcLink(s, gnss::SatId::parse("G03"), "L1C", 1, ArcLink::Break));
  EXPECT_EQ(s.epochs[1].carriers[2].link, ArcLink::Break);
  EXPECT_EQ(s.epochs[1].carriers[1].link, ArcLink::Auto);
  EXPECT_EQ(s.epochs[0].carriers[2].link, ArcLink::Auto);
  EXPECT_FALSE(setArcLink(s, gnss::SatId::parse("G03"), "L1C", 5, ArcLink::Break));
  EXPECT_FALSE(setArcLink(s, gnss::SatId::parse("G09"), "L1C", 0, ArcLink::Break));
}

// Dropping a carrier takes its SD and its DD (value, covariance row and column) over the span;
// the other DD keeps its own numbers; a set left empty goes; a reference is never dropped.
TEST(CarrierEdits, DropRemovesTheSatellitesCarrierButNeverAReference) {
  Session s = twoEpochs();
  EXPECT_TRUE(dropCarrier(s, gnss::SatId::parse("G02"), "L1C", 1, 1));
  ASSERT_EQ(s.epochs[0].sets[0].size(), 2u);  // epoch 0 untouched
  const auto& set = s.epochs[1].sets[0];
  ASSERT_EQ(set.size(), 1u);
  EXPECT_EQ(set.sats[0], gnss::SatId::parse("G03"));
  EXPECT_DOUBLE_EQ(set.values(0), 20.0);
  EXPECT_DOUBLE_EQ(set.metres(0), 4.0);
  EXPECT_DOUBLE_EQ(set.covariance(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(set.covarianceMetres(0, 0), 0.12);
  EXPECT_EQ(set.wavelengths.size(), 1u);
  EXPECT_EQ(set.slipFlag, std::vector<bool>{true});
  ASSERT_EQ(s.epochs[1].carriers.size(), 2u);
  EXPECT_EQ(s.epochs[1].carriers[1].sat, gnss::SatId::parse("G03"));

  EXPECT_TRUE(dropCarrier(s, gnss::SatId::parse("G03"), "L1C", 1, 1));
  EXPECT_TRUE(s.epochs[1].sets.empty());  // nothing left to difference
  const Session before = s;
  EXPECT_FALSE(dropCarrier(s, gnss::SatId::parse("G01"), "L1C", 0, 1));  // the reference at epoch 0
  EXPECT_EQ(s.epochs[0].carriers.size(), before.epochs[0].carriers.size());
  EXPECT_EQ(s.epochs[0].sets[0].size(), 2u);
  EXPECT_TRUE(dropCarrier(s, gnss::SatId::parse("G02"), "L2W", 0, 1));  // another signal: nothing to drop
  EXPECT_EQ(s.epochs[0].sets[0].size(), 2u);
}

}  // namespace
}  // namespace slipguard::graph
