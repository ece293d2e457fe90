// DoubleDifferencer on a constructed GLONASS (FDMA) epoch: each satellite's own wavelength from
// its channel, carrier and Doppler DDs formed in metres (values = metres), the receiver clock
// cancelling there although it does not in cycles, the covariance in metres, a GPS group of the
// same epoch untouched, and a satellite without a known channel left out and reported.
#include "slipguard/core/constants.h"
#include "slipguard/gnss/double_difference.h"

#include <gtest/gtest.h>

#include <cmath>

namespace slipguard::gnss {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kC = constants::kSpeedOfLight;

double lambdaG1(int k) { return kC / (1602.0e6 + 0.5625e6 * k); }

// A satellite seen at `range` (m) with integer ambiguity `n` and a receiver clock of `clock` (m):
// code = range + clock, carrier (cycles) = (range + clock) / lambda + n, Doppler = -rate / lambda.
SatelliteObservation sat(const char* id, double lambda, double range, double clock, double n, double rate) {
  SatelliteObservation s;
  s.sat = SatId::parse(id);
  s.values["C1C"] = {range + clock, 0, 7};
  s.values["L1C"] = {(range + clock) / lambda + n, 0, 7};
  s.values["D1C"] = {-rate / lambda, 0, 7};
  return s;
}

ObservationEpoch epoch(std::vector<SatelliteObservation> sats) {
  ObservationEpoch e;
  e.time = GpsTime(1400000000, 0.0);
  e.satellites = std::move(sats);
  return e;
}

struct Glonass {
  const char* id;
  int channel;
  double roverRange, baseRange, nRover, nBase, rate;
  double elevation;  // deg
};

const Glonass kSats[] = {
    {"R01", 1, 20000123.25, 20000456.5, 120, -37, 310.0, 70},
    {"R02", -4, 21000987.75, 21000321.0, -55, 18, -120.0, 45},
    {"R03", 5, 22000555.5, 22000111.25, 7, 301, 45.0, 25},
};

struct Built {
  ObservationEpoch rover, base;
  std::map<SatId, double> elevations;
};

// Rover and base with clocks of 3000 km and -1200 km (a millisecond-class receiver clock).
Built build() {
  Built b;
  const double roverClock = 3.0e6, baseClock = -1.2e6;
  std::vector<SatelliteObservation> rover, base;
  for (const auto& g : kSats) {
    rover.push_back(sat(g.id, lambdaG1(g.channel), g.roverRange, roverClock, g.nRover, g.rate));
    base.push_back(sat(g.id, lambdaG1(g.channel), g.baseRange, baseClock, g.nBase, 0.0));
    b.elevations[SatId::parse(g.id)] = g.elevation * kDeg;
  }
  // A GPS pair in the same epoch: its group stays a one-wavelength (integer) one.
  const double l1 = kC / constants::kFreqL1;
  rover.push_back(sat("G05", l1, 20500000.0, roverClock, 11, 0.0));
  rover.push_back(sat("G07", l1, 20600000.0, roverClock, -4, 0.0));
  base.push_back(sat("G05", l1, 20500010.0, baseClock, 3, 0.0));
  base.push_back(sat("G07", l1, 20600020.0, baseClock, 9, 0.0));
  b.elevations[SatId::parse("G05")] = 60 * kDeg;
  b.elevations[SatId::parse("G07")] = 30 * kDeg;
  b.rover = epoch(rover);
  b.base = epoch(base);
  return b;
}

DoubleDifferenceOptions withChannels() {
  DoubleDifferenceOptions o;
  o.systems = "GR";
  o.glonassChannels = {{1, 1}, {2, -4}, {3, 5}};
  return o;
}

TEST(DoubleDifferenceGlonass, CarrierInMetresWithEachSatellitesWavelength) {
  const Built b = build();
  DoubleDifferencer dd(withChannels());
  const auto out = dd.process(b.rover, b.base, b.elevations);
  ASSERT_TRUE(out);
  EXPECT_TRUE(out->withoutChannel.empty());
  const auto* carrier = out->find(GnssSystem::Glonass, '1', DdObservable::Carrier);
  ASSERT_NE(carrier, nullptr);
  EXPECT_TRUE(carrier->fdma);
  EXPECT_EQ(carrier->wavelength, 0.0);  // no common wavelength
  EXPECT_EQ(carrier->reference, SatId::parse("R01"));  // highest
  ASSERT_EQ(carrier->sats, (std::vector<SatId>{SatId::parse("R02"), SatId::parse("R03")}));
  EXPECT_DOUBLE_EQ(carrier->referenceWavelength, lambdaG1(1));
  ASSERT_EQ(carrier->wavelengths.size(), 2u);
  EXPECT_DOUBLE_EQ(carrier->wavelengths[0], lambdaG1(-4));
  EXPECT_DOUBLE_EQ(carrier->wavelengths[1], lambdaG1(5));
  EXPECT_DOUBLE_EQ(carrier->wavelengthOf(SatId::parse("R03")), lambdaG1(5));
  EXPECT_DOUBLE_EQ(carrier->wavelengthOf(SatId::parse("R01")), lambdaG1(1));
  EXPECT_EQ(carrier->wavelengthOf(SatId::parse("R09")), 0.0);

  // DD_i = (range DD) + lambda_i N_i - lambda_ref N_ref with N the SD integers: the clocks
  // (4200 km of SD clock, 22 million cycles that differ by satellite) cancel in metres.
  const Glonass& ref = kSats[0];
  for (int i = 0; i < 2; ++i) {
    const Glonass& g = kSats[i + 1];
    const double rangeDd = (g.roverRange - g.baseRange) - (ref.roverRange - ref.baseRange);
    const double expected = rangeDd + lambdaG1(g.channel) * (g.nRover - g.nBase) - lambdaG1(ref.channel) * (ref.nRover - ref.nBase);
    EXPECT_NEAR(carrier->metres(i), expected, 2e-7) << g.id;  // the phases' rounding (~1e-8 cycles of 2e8)
    EXPECT_EQ(carrier->values(i), carrier->metres(i));
  }
  // The DD of cycles would not cancel the clock: it is off by thousands of cycles.
  const double cyclesDd = (b.rover.satellites[1].values.at("L1C").value - b.base.satellites[1].values.at("L1C").value) -
                          (b.rover.satellites[0].values.at("L1C").value - b.base.satellites[0].values.at("L1C").value);
  EXPECT_GT(std::abs(cyclesDd * lambdaG1(-4) - carrier->metres(0)), 1000.0);

  // Covariance in metres, as for CDMA: 2 sigma^2(el) per SD, the reference's on every element.
  const double sRef = 2 * elevationVariance(0.003, 0.003, 70 * kDeg);
  const double s3 = 2 * elevationVariance(0.003, 0.003, 25 * kDeg);
  EXPECT_DOUBLE_EQ(carrier->covarianceMetres(1, 1), s3 + sRef);
  EXPECT_DOUBLE_EQ(carrier->covarianceMetres(0, 1), sRef);
  EXPECT_EQ(carrier->covariance, carrier->covarianceMetres);
}

TEST(DoubleDifferenceGlonass, CodeAndDopplerInMetres) {
  const Built b = build();
  DoubleDifferencer dd(withChannels());
  const auto out = dd.process(b.rover, b.base, b.elevations);
  ASSERT_TRUE(out);
  const auto* code = out->find(GnssSystem::Glonass, '1', DdObservable::Code);
  const auto* doppler = out->find(GnssSystem::Glonass, '1', DdObservable::Doppler);
  ASSERT_NE(code, nullptr);
  ASSERT_NE(doppler, nullptr);
  const Glonass &ref = kSats[0], &g = kSats[2];
  EXPECT_NEAR(code->metres(1), (g.roverRange - g.baseRange) - (ref.roverRange - ref.baseRange), 1e-8);
  // Range rate: -lambda_i D_i per satellite first, so the DD is the rate difference.
  EXPECT_NEAR(doppler->metres(1), g.rate - ref.rate, 1e-9);
  EXPECT_EQ(doppler->values(1), doppler->metres(1));
}

TEST(DoubleDifferenceGlonass, GpsGroupOfTheSameEpochStaysOneWavelength) {
  const Built b = build();
  DoubleDifferencer dd(withChannels());
  const auto out = dd.process(b.rover, b.base, b.elevations);
  ASSERT_TRUE(out);
  const auto* gps = out->find(GnssSystem::Gps, '1', DdObservable::Carrier);
  ASSERT_NE(gps, nullptr);
  EXPECT_FALSE(gps->fdma);
  const double l1 = kC / constants::kFreqL1;
  EXPECT_DOUBLE_EQ(gps->wavelength, l1);
  EXPECT_DOUBLE_EQ(gps->wavelengthOf(gps->sats[0]), l1);
  // Cycles, and the DD of the integers: (-4 - 9) - (11 - 3) = -21 (plus the range DD).
  EXPECT_NEAR(gps->values(0) - (10.0 - 20.0) / l1, -21.0, 1e-6);
}

TEST(DoubleDifferenceGlonass, SatelliteWithoutChannelIsLeftOutAndReported) {
  const Built b = build();
  DoubleDifferenceOptions o = withChannels();
  o.glonassChannels.erase(3);    // R03: no channel
  o.glonassChannels[2] = 40;     // R02: out of range (a corrupt header), no wavelength either
  DoubleDifferencer dd(o);
  const auto out = dd.process(b.rover, b.base, b.elevations);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->withoutChannel, (std::vector<SatId>{SatId::parse("R02"), SatId::parse("R03")}));
  // One GLONASS satellite left: no GLONASS group, the GPS one is formed as before.
  EXPECT_EQ(out->find(GnssSystem::Glonass, '1', DdObservable::Carrier), nullptr);
  EXPECT_NE(out->find(GnssSystem::Gps, '1', DdObservable::Carrier), nullptr);

  o.glonassChannels = {{1, 1}, {2, -4}};  // R03 unknown only: R01 and R02 still differenced
  DoubleDifferencer two(o);
  const auto out2 = two.process(b.rover, b.base, b.elevations);
  ASSERT_TRUE(out2);
  EXPECT_EQ(out2->withoutChannel, std::vector<SatId>{SatId::parse("R03")});
  const auto* carrier = out2->find(GnssSystem::Glonass, '1', DdObservable::Carrier);
  ASSERT_NE(carrier, nullptr);
  EXPECT_EQ(carrier->sats, std::vector<SatId>{SatId::parse("R02")});
  EXPECT_DOUBLE_EQ(carrier->wavelengths[0], lambdaG1(-4));
}

}  // namespace
}  // namespace slipguard::gnss
