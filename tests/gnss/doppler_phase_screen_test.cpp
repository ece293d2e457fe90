// The Doppler-phase slip pre-screen on synthetic SD carriers and Dopplers of a few satellites:
// the RINEX sign, the threshold from the noise model, a one-cycle slip on one signal, a clock
// step common to all satellites (not a slip), too few satellites, a gap, and the false-alarm rate.
#include "slipguard/core/error.h"
#include "slipguard/gnss/doppler_phase_screen.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

namespace slipguard::gnss {
namespace {

const GpsTime kT0(1400000000, 0.0);
constexpr double kPi = 3.14159265358979323846;
constexpr double kLambda1 = 299792458.0 / 1575.42e6, kLambda2 = 299792458.0 / 1227.60e6;

// `n` GPS satellites with L1 and L2; SD range rho = r0 + v t + a t^2 / 2 (exact under the
// trapezoid) plus a clock term common to all (m); RINEX-signed Doppler -(range rate)/lambda.
struct Scene {
  int n = 6;
  double elevation = kPi / 2;
  DopplerPhaseSample sample(int s, char band, double t, double clockMetres = 0, double clockRate = 0) const {
    const double lambda = band == '1' ? kLambda1 : kLambda2;
    const double v = 40.0 * (s - 2.5), a = 0.01 * s;
    DopplerPhaseSample x;
    x.sat = SatId{GnssSystem::Gps, s + 1};
    x.signal = band == '1' ? "L1C" : "L2W";
    x.wavelength = lambda;
    x.elevation = elevation;
    x.phaseCycles = (1000.0 * s + v * t + 0.5 * a * t * t + clockMetres) / lambda + 17.0;
    x.dopplerHz = -(v + a * t + clockRate) / lambda;
    return x;
  }
  std::vector<DopplerPhaseSample> epoch(double t, double clockMetres = 0, double clockRate = 0) const {
    std::vector<DopplerPhaseSample> out;
    for (int s = 0; s < n; ++s)
      for (char band : {'1', '2'}) out.push_back(sample(s, band, t, clockMetres, clockRate));
    return out;
  }
};

TEST(DopplerPhaseScreen, ThePhaseFollowsMinusTheDoppler) {
  DopplerPhaseScreen screen;
  const Scene scene;
  for (const auto& j : screen.testEpoch(kT0, scene.epoch(0.0))) EXPECT_FALSE(j.has_value());
  for (const auto& j : screen.testEpoch(kT0 + 1.0, scene.epoch(1.0))) {
    ASSERT_TRUE(j.has_value());
    EXPECT_NEAR(j->statistic, 0.0, 1e-6);
    EXPECT_FALSE(j->slip);
  }
}

TEST(DopplerPhaseScreen, ThresholdFromTheNoiseModel) {
  DopplerPhaseScreen screen;  // carrier a = b = 3 mm, Doppler a = b = 5 cm/s, false alarm 1e-4
  Scene scene;
  scene.n = 4;
  screen.testEpoch(kT0, scene.epoch(0.0));
  const auto jumps = screen.testEpoch(kT0 + 1.0, scene.epoch(1.0));
  // One sample: 4 sL^2 + dt^2 sD^2 at the zenith (s^2 = a^2 + b^2); the median of the 6 signals of
  // the 3 other satellites adds pi/12 of the same.
  const double v = 4.0 * 1.8e-5 + 0.005;
  ASSERT_TRUE(jumps[0].has_value());
  EXPECT_NEAR(jumps[0]->threshold, 3.890592 * std::sqrt(v * (1.0 + kPi / 12.0)) / kLambda1, 1e-5);
  EXPECT_NEAR(jumps[1]->threshold, 3.890592 * std::sqrt(v * (1.0 + kPi / 12.0)) / kLambda2, 1e-5);
  // That is 1.6 L1 cycles: the 5 cm/s model cannot vouch for a one-cycle slip at 1e-4.
  EXPECT_GT(jumps[0]->threshold, 1.5);
}

DopplerPhaseScreenOptions realisticDoppler(double sigma) {
  DopplerPhaseScreenOptions options;
  options.dopplerSigmaA = sigma;  // at any elevation
  options.dopplerSigmaB = 0.0;
  return options;
}

// Noise on each receiver's carrier (a = b = 3 mm at the zenith) and Doppler (`sigma` m/s): the
// single difference has sqrt 2 of that.
void addNoise(std::vector<DopplerPhaseSample>& samples, std::mt19937& rng, double sigma) {
  std::normal_distribution<double> carrier(0.0, std::sqrt(2.0 * 1.8e-5)), doppler(0.0, std::sqrt(2.0) * sigma);
  for (auto& s : samples) {
    s.phaseCycles += carrier(rng) / s.wavelength;
    s.dopplerHz += doppler(rng) / s.wavelength;
  }
}

// A slip of one cycle on L2 of one satellite shows on that signal only. With 5 cm/s per Doppler
// the 1e-4 threshold is 1.12 L1 cycles (0.87 L2 cycles); with 2 cm/s, 0.5 L1 cycles.
TEST(DopplerPhaseScreen, FlagsAOneCycleSlipOnTheSignalThatSlipped) {
  for (double sigma : {0.05, 0.02}) {
    DopplerPhaseScreen screen(realisticDoppler(sigma));
    const Scene scene;
    screen.testEpoch(kT0, scene.epoch(0.0));
    auto samples = scene.epoch(1.0);
    const std::size_t l1 = sigma < 0.03 ? 4 : 5;  // G03 L1C at 2 cm/s, G03 L2W at 5 cm/s
    samples[l1].phaseCycles += 1.0;
    const auto jumps = screen.testEpoch(kT0 + 1.0, samples);
    for (std::size_t i = 0; i < jumps.size(); ++i) {
      ASSERT_TRUE(jumps[i].has_value());
      EXPECT_EQ(jumps[i]->slip, i == l1) << "sigma " << sigma << ", sample " << i;
    }
    EXPECT_NEAR(jumps[l1]->statistic, 1.0, 1e-6);
  }
  // Noise-free, one L1 cycle is under the 5 cm/s threshold: the honest limit of this screen.
  DopplerPhaseScreen screen(realisticDoppler(0.05));
  const Scene scene;
  screen.testEpoch(kT0, scene.epoch(0.0));
  auto samples = scene.epoch(1.0);
  samples[4].phaseCycles += 1.0;
  const auto j = screen.testEpoch(kT0 + 1.0, samples)[4];
  EXPECT_FALSE(j->slip);
  EXPECT_NEAR(j->threshold, 1.115, 0.01);
}

TEST(DopplerPhaseScreen, FindsOneCycleL1SlipsInNoiseAtTwoCentimetresPerSecond) {
  // At 2 cm/s the threshold is ~0.5 L1 cycles and the residual's sigma ~0.12: nearly every
  // one-cycle slip is flagged (P ~ 1 - 2e-5).
  DopplerPhaseScreen screen(realisticDoppler(0.02));
  std::mt19937 rng(5);
  const Scene scene;
  int found = 0;
  const int trials = 2000;
  for (int k = 0; k <= trials; ++k) {
    auto samples = scene.epoch(k, 0.0);
    addNoise(samples, rng, 0.02);
    for (auto& s : samples)
      if (s.sat == SatId::parse("G02") && s.signal == "L1C") s.phaseCycles += k;  // one more cycle every epoch
    const auto jumps = screen.testEpoch(kT0 + k, samples);
    found += k > 0 && jumps[2]->slip;
  }
  EXPECT_GT(found, trials - 5);
}

TEST(DopplerPhaseScreen, AClockStepCommonToAllSatellitesIsNoSlip) {
  // A steered receiver's clock jumps (1 ms = 300 km in every phase of that receiver) and its
  // drift changes; both are common to the epoch's satellites and removed by the median.
  DopplerPhaseScreen screen(realisticDoppler(0.05));
  std::mt19937 rng(9);
  const Scene scene;
  for (int k = 0; k < 20; ++k) {
    const double clock = k >= 10 ? 299792.458 + 3.0 * (k - 10) : 0.0;  // a 1 ms jump, then 3 m/s drift
    auto samples = scene.epoch(k, clock, k >= 10 ? 0.5 : 0.0);         // Doppler sees half the drift
    addNoise(samples, rng, 0.05);
    const auto jumps = screen.testEpoch(kT0 + k, samples);
    for (const auto& j : jumps) {
      ASSERT_EQ(j.has_value(), k > 0);
      if (j) {
        EXPECT_FALSE(j->slip) << "epoch " << k << ": " << j->statistic << " > " << j->threshold;
      }
    }
  }
}

TEST(DopplerPhaseScreen, NeedsTwoOtherSatellitesOfTheSystem) {
  DopplerPhaseScreen screen;
  Scene scene;
  scene.n = 2;
  screen.testEpoch(kT0, scene.epoch(0.0));
  for (const auto& j : screen.testEpoch(kT0 + 1.0, scene.epoch(1.0))) EXPECT_FALSE(j.has_value());
  scene.n = 3;
  screen.testEpoch(kT0 + 2.0, scene.epoch(2.0));
  for (const auto& j : screen.testEpoch(kT0 + 3.0, scene.epoch(3.0))) EXPECT_TRUE(j.has_value());
}

TEST(DopplerPhaseScreen, AfterAGapOrWithoutDopplerThereIsNoTest) {
  DopplerPhaseScreen screen;  // maxGap 10 s
  const Scene scene;
  screen.testEpoch(kT0, scene.epoch(0.0));
  for (const auto& j : screen.testEpoch(kT0 + 30.0, scene.epoch(30.0))) EXPECT_FALSE(j.has_value());
  auto samples = scene.epoch(31.0);
  samples[0].dopplerHz = std::numeric_limits<double>::quiet_NaN();
  const auto jumps = screen.testEpoch(kT0 + 31.0, samples);
  EXPECT_FALSE(jumps[0].has_value());
  EXPECT_TRUE(jumps[1].has_value());
}

TEST(DopplerPhaseScreen, FalseAlarmsOnModelledNoiseStayNearTheirRate) {
  // 10 satellites x L1, L2 x 5001 epochs = 1e5 tests at 1e-3, noise of the modelled size: 100
  // expected if the median's variance were exact; pi/(2m) is a little above it (~95 then).
  DopplerPhaseScreenOptions options;
  options.falseAlarm = 1e-3;
  DopplerPhaseScreen screen(options);
  std::mt19937 rng(17);
  Scene scene;
  scene.n = 10;
  scene.elevation = 0.7;
  const double s = std::sin(0.7);
  int tests = 0, flags = 0;
  for (int k = 0; k <= 5000; ++k) {
    auto samples = scene.epoch(k);
    std::normal_distribution<double> carrier(0.0, std::sqrt(2.0 * (9e-6 + 9e-6 / (s * s))));
    std::normal_distribution<double> doppler(0.0, std::sqrt(2.0) * std::sqrt(0.0025 + 0.0025 / (s * s)));
    for (auto& x : samples) {
      x.phaseCycles += carrier(rng) / x.wavelength;
      x.dopplerHz += doppler(rng) / x.wavelength;
    }
    for (const auto& j : screen.testEpoch(kT0 + k, samples)) {
      tests += j.has_value();
      flags += j && j->slip;
    }
  }
  std::cout << flags << " flags in " << tests << " tests at 1e-3\n";
  EXPECT_EQ(tests, 100000);
  EXPECT_GT(flags, 60);
  EXPECT_LT(flags, 150);
}

TEST(DopplerPhaseScreen, RejectsAFalseAlarmRateOutsideZeroOne) {
  DopplerPhaseScreenOptions options;
  options.falseAlarm = 0.0;
  EXPECT_THROW(DopplerPhaseScreen{options}, Error);
  options.falseAlarm = 1.0;
  EXPECT_THROW(DopplerPhaseScreen{options}, Error);
}

}  // namespace
}  // namespace slipguard::gnss
