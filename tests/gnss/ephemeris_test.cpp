// Ephemeris selection (health, validity interval per system, nearest toe, Galileo message
// type) and single-frequency group delays.
#include "slipguard/core/constants.h"
#include "slipguard/gnss/ephemeris_store.h"
#include "slipguard/gnss/rinex_nav.h"

#include <gtest/gtest.h>

using namespace slipguard;
using namespace slipguard::gnss;

namespace {

const GpsTime kT0 = GpsTime::fromWeekSow(2320, 115200.0);

KeplerEphemeris ephemeris(const std::string& sat, double toeOffset, double iode = 1) {
  KeplerEphemeris e;
  e.sat = SatId::parse(sat);
  e.toe = kT0 + toeOffset;
  e.toc = e.toe;
  e.toeSeconds = e.toe.secondsOfWeek();
  e.iode = iode;
  e.sqrtA = 5153.6;
  e.e = 0.01;
  e.i0 = 0.96;
  return e;
}

}  // namespace

TEST(EphemerisSelection, PicksTheNearestToeWithinTheFitInterval) {
  EphemerisStore store;
  store.add(ephemeris("G05", 0.0, 1));
  store.add(ephemeris("G05", 7200.0, 2));
  store.add(ephemeris("G05", 14400.0, 3));
  EXPECT_EQ(store.selectKepler(SatId::parse("G05"), kT0 + 3000.0)->iode, 1);
  EXPECT_EQ(store.selectKepler(SatId::parse("G05"), kT0 + 3700.0)->iode, 2);
  EXPECT_EQ(store.selectKepler(SatId::parse("G05"), kT0 + 14400.0 + 7199.0)->iode, 3);
  // Fit interval 4 h (flag 0 or 4): usable 2 h either side of toe, no further.
  EXPECT_EQ(store.selectKepler(SatId::parse("G05"), kT0 + 14400.0 + 7201.0), nullptr);
  EXPECT_EQ(store.selectKepler(SatId::parse("G05"), kT0 - 7201.0), nullptr);
  EXPECT_EQ(store.selectKepler(SatId::parse("G07"), kT0), nullptr);
  EXPECT_FALSE(store.satelliteState(SatId::parse("G05"), kT0 - 7201.0));
  EXPECT_TRUE(store.satelliteState(SatId::parse("G05"), kT0 - 7199.0));
}

TEST(EphemerisSelection, HonoursALongerGpsFitIntervalAndOtherSystemsLimits) {
  KeplerEphemeris g = ephemeris("G01", 0.0);
  g.fitInterval = 6.0;  // hours
  EXPECT_DOUBLE_EQ(g.validityHalfWidth(), 3 * 3600.0);
  g.fitInterval = 0.0;
  EXPECT_DOUBLE_EQ(g.validityHalfWidth(), 2 * 3600.0);
  g.fitInterval = 1.0;  // the fit interval flag written in place of hours: still the nominal 4 h
  EXPECT_DOUBLE_EQ(g.validityHalfWidth(), 2 * 3600.0);
  EXPECT_DOUBLE_EQ(ephemeris("E01", 0).validityHalfWidth(), 4 * 3600.0);
  EXPECT_DOUBLE_EQ(ephemeris("C20", 0).validityHalfWidth(), 6 * 3600.0);
  EXPECT_DOUBLE_EQ(ephemeris("J02", 0).validityHalfWidth(), 2 * 3600.0);
}

TEST(EphemerisSelection, SkipsUnhealthyEphemerides) {
  EphemerisStore store;
  KeplerEphemeris bad = ephemeris("G05", 0.0, 1);
  bad.health = 1;
  store.add(bad);
  store.add(ephemeris("G05", 5400.0, 2));
  EXPECT_EQ(store.selectKepler(SatId::parse("G05"), kT0)->iode, 2);
  EphemerisStore onlyBad;
  onlyBad.add(bad);
  EXPECT_EQ(onlyBad.selectKepler(SatId::parse("G05"), kT0), nullptr);
}

TEST(EphemerisSelection, GalileoPrefersTheRequestedMessageType) {
  KeplerEphemeris inav = ephemeris("E11", 0.0, 10);
  inav.galileoNav = GalileoNavType::INav;
  KeplerEphemeris fnav = ephemeris("E11", 600.0, 11);
  fnav.galileoNav = GalileoNavType::FNav;
  EphemerisStore store;
  store.add(inav);
  store.add(fnav);
  const SatId e11 = SatId::parse("E11");
  EXPECT_EQ(store.selectKepler(e11, kT0 + 600.0, GalileoNavType::INav)->iode, 10);
  EXPECT_EQ(store.selectKepler(e11, kT0, GalileoNavType::FNav)->iode, 11);
  EphemerisStore onlyF;
  onlyF.add(fnav);
  EXPECT_EQ(onlyF.selectKepler(e11, kT0, GalileoNavType::INav)->iode, 11);  // fallback
  // Galileo health bits: an E5a (F/NAV) flag does not disable an I/NAV ephemeris.
  inav.health = 0x10;  // E5a HS
  EXPECT_TRUE(inav.healthy());
  inav.health = 0x02;  // E1-B HS
  EXPECT_FALSE(inav.healthy());
  fnav.health = 0x02;
  EXPECT_TRUE(fnav.healthy());
}

TEST(EphemerisSelection, GlonassWithinThirtyMinutes) {
  GlonassEphemeris g;
  g.sat = SatId::parse("R01");
  g.toe = kT0;
  g.position = Eigen::Vector3d(2.55e7, 0, 0);
  EphemerisStore store;
  store.add(g);
  EXPECT_NE(store.selectGlonass(g.sat, kT0 + 1799.0), nullptr);
  EXPECT_EQ(store.selectGlonass(g.sat, kT0 + 1801.0), nullptr);
  g.health = 1;
  EphemerisStore bad;
  bad.add(g);
  EXPECT_EQ(bad.selectGlonass(g.sat, kT0), nullptr);
}

TEST(EphemerisSelection, RealTimeUsesOnlyWhatHasBeenBroadcast) {
  // toe 0 broadcast 2 h before, toe +2 h broadcast 60 s before its toe (as the simulator writes).
  EphemerisStore store;
  KeplerEphemeris early = ephemeris("G05", 0.0, 1), late = ephemeris("G05", 7200.0, 2);
  early.transmissionTime = early.toeSeconds - 7200.0;
  late.transmissionTime = late.toeSeconds - 60.0;
  store.add(early);
  store.add(late);
  const SatId g05 = SatId::parse("G05");
  const GpsTime t = kT0 + 5000.0;  // nearer the later toe
  EXPECT_EQ(store.selectKepler(g05, t)->iode, 2);  // post-processing: every record from the start
  EXPECT_EQ(*EphemerisStore::transmissionTimeOf(late), kT0 + 7140.0);
  store.setReceivedBy(t);
  EXPECT_EQ(store.selectKepler(g05, t)->iode, 1);  // in real time the later one is not out yet
  EXPECT_FALSE(store.awaitingEphemeris(g05, t));
  store.setReceivedBy(kT0 + 7140.0);
  EXPECT_EQ(store.selectKepler(g05, kT0 + 7140.0)->iode, 2);  // from its transmission on
  // A satellite whose only record is the later one (nagoya_static's C09): it waits for it.
  KeplerEphemeris only = late;
  only.sat = SatId::parse("G09");
  store.add(only);
  store.setReceivedBy(kT0 + 1000.0);
  EXPECT_EQ(store.selectKepler(only.sat, kT0 + 1000.0), nullptr);
  EXPECT_TRUE(store.awaitingEphemeris(only.sat, kT0 + 1000.0));
  EXPECT_FALSE(store.awaitingEphemeris(SatId::parse("G07"), kT0 + 1000.0));  // no record at all: not waiting
  store.setReceivedBy(std::nullopt);
  EXPECT_EQ(store.selectKepler(only.sat, kT0 + 1000.0)->iode, 2);
  EXPECT_FALSE(store.awaitingEphemeris(only.sat, kT0 + 1000.0));
}

TEST(EphemerisSelection, TransmissionTimeAcrossTheWeekAndUnknown) {
  KeplerEphemeris e = ephemeris("E11", 0.0);
  e.toe = GpsTime::fromWeekSow(2320, 600.0);  // just after the week starts
  e.toeSeconds = 600.0;
  e.transmissionTime = 604500.0;  // broadcast in the week before, 15 min earlier
  EXPECT_EQ(*EphemerisStore::transmissionTimeOf(e), GpsTime::fromWeekSow(2319, 604500.0));
  e.transmissionTime = 0.9999e9;  // RINEX's unknown: never gated
  EXPECT_FALSE(EphemerisStore::transmissionTimeOf(e).has_value());
  EphemerisStore store;
  store.add(e);
  store.setReceivedBy(GpsTime::fromWeekSow(2319, 0.0));
  EXPECT_NE(store.selectKepler(e.sat, e.toe), nullptr);
}

TEST(EphemerisSelection, ToeSpanCoversEveryRecord) {
  EphemerisStore store;
  EXPECT_FALSE(store.toeSpan());
  store.add(ephemeris("G05", 7200.0));
  store.add(ephemeris("E05", -3600.0));
  const auto span = store.toeSpan();
  ASSERT_TRUE(span);
  EXPECT_EQ(span->first, kT0 - 3600.0);
  EXPECT_EQ(span->second, kT0 + 7200.0);
}

TEST(GroupDelay, ScalesTgdByFrequencyPerSystem) {
  KeplerEphemeris g = ephemeris("G05", 0);
  g.tgd1 = -1.0e-8;
  EXPECT_DOUBLE_EQ(groupDelay(g, "C1C"), -1.0e-8);
  // IS-GPS-200 20.3.3.3.3.2: L2 P(Y) uses gamma TGD with gamma = (1575.42/1227.6)^2 = 77^2/60^2.
  EXPECT_NEAR(groupDelay(g, "C2W"), -1.0e-8 * (77.0 * 77.0) / (60.0 * 60.0), 1e-22);
  EXPECT_DOUBLE_EQ(groupDelay(g, "C5Q"), 0.0);

  KeplerEphemeris e = ephemeris("E04", 0);
  e.tgd1 = -1.6e-9;  // BGD E5a/E1
  e.tgd2 = -2.3e-9;  // BGD E5b/E1
  e.galileoNav = GalileoNavType::INav;
  EXPECT_DOUBLE_EQ(groupDelay(e, "C1C"), -2.3e-9);
  e.galileoNav = GalileoNavType::FNav;
  EXPECT_DOUBLE_EQ(groupDelay(e, "C1C"), -1.6e-9);
  EXPECT_NEAR(groupDelay(e, "C5Q"), -1.6e-9 * (154.0 * 154.0) / (115.0 * 115.0), 1e-22);
  EXPECT_NEAR(groupDelay(e, "C7Q"), -2.3e-9 * (154.0 * 154.0) / (118.0 * 118.0), 1e-22);

  KeplerEphemeris c = ephemeris("C20", 0);
  c.tgd1 = -4.9e-9, c.tgd2 = -1.0e-8;
  EXPECT_DOUBLE_EQ(groupDelay(c, "C2I"), -4.9e-9);
  EXPECT_DOUBLE_EQ(groupDelay(c, "C7I"), -1.0e-8);
  EXPECT_DOUBLE_EQ(groupDelay(c, "C6I"), 0.0);  // B3I is the clock reference
  EXPECT_DOUBLE_EQ(groupDelay(c, "C1X"), 0.0);  // B1C: TGD1 is B1I's, not B1C's
}
