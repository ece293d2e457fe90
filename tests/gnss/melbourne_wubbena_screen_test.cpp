// The Melbourne-Wubbena slip pre-screen: the combination is free of geometry and ionosphere,
// its threshold follows the code/carrier noise model and the false-alarm probability, it flags
// a one-cycle slip on L1 alone, it is blind (by construction) to equal slips on both bands, and
// a gap or a flag starts a new arc.
#include "slipguard/core/error.h"
#include "slipguard/gnss/melbourne_wubbena_screen.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

namespace slipguard::gnss {
namespace {

const SatId kSat = SatId::parse("G05");
const GpsTime kT0(1400000000, 0.0);
constexpr double kPi = 3.14159265358979323846;
constexpr double kC = 299792458.0;
constexpr double kF1 = 1575.42e6, kF2 = 1227.60e6;  // GPS L1, L2
const double kLambda1 = kC / kF1, kLambda2 = kC / kF2;

// SD observations of a range `rho`, an L1 ionospheric delay `iono` (m) and ambiguities n1, n2.
DualBandSingleDifference observe(double rho, double iono, double n1, double n2) {
  const double gamma = (kF1 / kF2) * (kF1 / kF2);
  DualBandSingleDifference sd;
  sd.wavelength1 = kLambda1;
  sd.wavelength2 = kLambda2;
  sd.phase1Cycles = (rho - iono) / kLambda1 + n1;
  sd.phase2Cycles = (rho - gamma * iono) / kLambda2 + n2;
  sd.code1Metres = rho + iono;
  sd.code2Metres = rho + gamma * iono;
  return sd;
}

TEST(MelbourneWubbenaScreen, IsTheWideLaneAmbiguityWhateverTheRangeAndIonosphere) {
  EXPECT_NEAR(melbourneWubbenaCycles(observe(3.0, 0.2, 7.0, 4.0)), 3.0, 1e-9);
  EXPECT_NEAR(melbourneWubbenaCycles(observe(-25.0, 1.5, 7.0, 4.0)), 3.0, 1e-9);
  EXPECT_NEAR(melbourneWubbenaCycles(observe(-25.0, 1.5, 8.0, 4.0)), 4.0, 1e-9);
}

TEST(MelbourneWubbenaScreen, ThresholdFromTheNoiseModel) {
  MelbourneWubbenaScreen screen;  // code a = b = 0.3 m, carrier a = b = 3 mm, false alarm 1e-4
  EXPECT_FALSE(screen.test(kSat, kT0, observe(1.0, 0.1, 0, 0), kPi / 2).has_value());
  const auto jump = screen.test(kSat, kT0 + 1.0, observe(1.0, 0.1, 0, 0), kPi / 2);
  ASSERT_TRUE(jump.has_value());
  // var(SD MW) = 2 [(f1^2 + f2^2) / (f1 - f2)^2 sL^2 + (f1^2 + f2^2) / (f1 + f2)^2 sP^2], s^2 = a^2 + b^2
  // at the zenith; in wide-lane cycles / lambda_WL^2; against a mean of one value: twice that.
  const double sumSquares = kF1 * kF1 + kF2 * kF2;
  const double metres = 2.0 * (sumSquares / std::pow(kF1 - kF2, 2) * 1.8e-5 + sumSquares / std::pow(kF1 + kF2, 2) * 0.18);
  const double lambdaWideLane = kC / (kF1 - kF2);
  const double one = metres / (lambdaWideLane * lambdaWideLane);
  EXPECT_NEAR(screen.variance(kLambda1, kLambda2, kPi / 2), one, 1e-12);
  EXPECT_NEAR(jump->threshold, 3.890592 * std::sqrt(2.0 * one), 1e-5);
  // The code makes it 2.7 wide-lane cycles against one value, 1.9 against a long arc's mean, at
  // 1e-4: the 0.3 m code model cannot vouch for a one-cycle wide-lane jump.
  EXPECT_NEAR(jump->threshold, 2.74, 0.01);
  EXPECT_FALSE(jump->slip);
  // After n values the mean's variance is sum / n^2.
  for (int k = 2; k < 10; ++k) screen.test(kSat, kT0 + k, observe(1.0, 0.1, 0, 0), kPi / 2);
  EXPECT_NEAR(screen.test(kSat, kT0 + 10.0, observe(1.0, 0.1, 0, 0), kPi / 2)->threshold,
              3.890592 * std::sqrt(one * (1.0 + 1.0 / 10.0)), 1e-5);
}

MelbourneWubbenaScreenOptions quietCode() {
  MelbourneWubbenaScreenOptions options;
  options.codeSigmaA = options.codeSigmaB = 0.1;  // ~0.2 wide-lane cycles: one cycle shows
  return options;
}

TEST(MelbourneWubbenaScreen, FlagsAOneCycleSlipOnL1Alone) {
  MelbourneWubbenaScreen screen(quietCode());
  for (int k = 0; k < 20; ++k) screen.test(kSat, kT0 + k, observe(2.0 + 0.3 * k, 0.1 + 0.001 * k, 5, 2), 0.8);
  const auto slip = screen.test(kSat, kT0 + 20.0, observe(8.0, 0.12, 6, 2), 0.8);
  ASSERT_TRUE(slip.has_value());
  EXPECT_TRUE(slip->slip);
  EXPECT_NEAR(slip->statistic, 1.0, 1e-9);
  EXPECT_LT(slip->threshold, 0.85);  // 0.1 m code at 46 degrees
  // The flag started a new arc at the new level: the next epoch is not flagged again.
  const auto next = screen.test(kSat, kT0 + 21.0, observe(8.3, 0.12, 6, 2), 0.8);
  ASSERT_TRUE(next.has_value());
  EXPECT_FALSE(next->slip);
  EXPECT_NEAR(next->statistic, 0.0, 1e-9);
}

// n cycles on both bands leave N1 - N2 as it was: MW cannot see them (the GF screen can, see
// geometry_free_screen.h), whatever n.
TEST(MelbourneWubbenaScreen, IsBlindToEqualSlipsOnBothBands) {
  MelbourneWubbenaScreen screen(quietCode());
  for (int k = 0; k < 20; ++k) screen.test(kSat, kT0 + k, observe(2.0, 0.1, 5, 2), 0.8);
  const auto equal = screen.test(kSat, kT0 + 20.0, observe(2.0, 0.1, 5 + 9, 2 + 9), 0.8);
  ASSERT_TRUE(equal.has_value());
  EXPECT_FALSE(equal->slip);
  EXPECT_NEAR(equal->statistic, 0.0, 1e-8);
}

TEST(MelbourneWubbenaScreen, AGapStartsANewArc) {
  MelbourneWubbenaScreen screen(quietCode());  // maxGap 10 s
  for (int k = 0; k < 5; ++k) screen.test(kSat, kT0 + k, observe(2.0, 0.1, 5, 2), 0.8);
  // Reacquired with another wide-lane ambiguity after 30 s: no test, and the arc starts there.
  EXPECT_FALSE(screen.test(kSat, kT0 + 34.0, observe(2.0, 0.1, 9, 2), 0.8).has_value());
  const auto after = screen.test(kSat, kT0 + 35.0, observe(2.0, 0.1, 9, 2), 0.8);
  ASSERT_TRUE(after.has_value());
  EXPECT_FALSE(after->slip);
  EXPECT_NEAR(after->threshold, 3.890592 * std::sqrt(2.0 * MelbourneWubbenaScreen(quietCode()).variance(kLambda1, kLambda2, 0.8)),
              1e-6);
}

TEST(MelbourneWubbenaScreen, FalseAlarmsOnModelledNoiseStayNearTheirRate) {
  // White noise of the modelled size on each of the eight undifferenced observations (code and
  // carrier, two bands, two receivers); arcs of 101 epochs (a gap between), so the mean's own
  // variance matters. 1e5 tests at 1e-3: 100 expected (+- 10), a little more since a false alarm
  // restarts the arc at its outlier (measured 121).
  MelbourneWubbenaScreenOptions options;
  options.falseAlarm = 1e-3;
  MelbourneWubbenaScreen screen(options);
  std::mt19937 rng(11);
  const double el = 0.6, s = std::sin(el);
  const double sigmaCarrier = std::sqrt(9e-6 + 9e-6 / (s * s)), sigmaCode = std::sqrt(0.09 + 0.09 / (s * s));
  std::normal_distribution<double> carrier(0.0, std::sqrt(2.0) * sigmaCarrier), code(0.0, std::sqrt(2.0) * sigmaCode);
  int tests = 0, flags = 0;
  for (int arc = 0; arc < 1000; ++arc)
    for (int k = 0; k < 101; ++k) {
      DualBandSingleDifference sd = observe(0.0, 0.0, 3, 1);
      sd.phase1Cycles += carrier(rng) / kLambda1;
      sd.phase2Cycles += carrier(rng) / kLambda2;
      sd.code1Metres += code(rng);
      sd.code2Metres += code(rng);
      const auto j = screen.test(kSat, kT0 + 1000.0 * arc + k, sd, el);
      tests += j.has_value();
      flags += j && j->slip;
    }
  std::cout << flags << " flags in " << tests << " tests at 1e-3\n";
  EXPECT_EQ(tests, 100000);
  EXPECT_GT(flags, 60);
  EXPECT_LT(flags, 150);
}

TEST(MelbourneWubbenaScreen, RejectsAFalseAlarmRateOutsideZeroOne) {
  MelbourneWubbenaScreenOptions options;
  options.falseAlarm = 0.0;
  EXPECT_THROW(MelbourneWubbenaScreen{options}, Error);
  options.falseAlarm = 1.0;
  EXPECT_THROW(MelbourneWubbenaScreen{options}, Error);
}

}  // namespace
}  // namespace slipguard::gnss
