// The noise model of a cluster whose IMUs sample off the cluster epochs (interpolation_noise.h):
// static simulated logs of four IMUs with known, unequal white noise (synthetic_noise.h), each
// IMU sampled at its own offset after the epochs' grid, fused; the per-IMU noise the weights come
// from, and the fused white noise as `fuse --noise` writes it (analyseCluster + clusterNoiseModel),
// against the truth: each IMU's configured density, and sqrt(sum w_i^2 N_i^2) for the fused
// signal (its density, which is what a preintegration over many epochs sees).
// Measured (seed 7, 600 s): fused / truth per axis 0.994-1.006 at 0, 1 and 5 ms and at mixed
// offsets; before the interpolation was accounted for, 0.940-0.949 at 1 ms, 0.788-0.798 at 5 ms,
// and per-IMU sigma 0.85 (1 ms) and 0.50 (5 ms) of the truth, weights off by up to 2x.
#include "slipguard/imu/allan_analysis.h"
#include "slipguard/imu/cluster_fusion.h"
#include "slipguard/imu/interpolation_noise.h"
#include "slipguard/imu/noise_estimation.h"
#include "slipguard/imu/synthetic_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace slipguard::imu {
namespace {

constexpr double kRateHz = 100.0;
constexpr double kGyroWhite = 1e-4;   // rad/sqrt(s), IMU 0
constexpr double kAccelWhite = 2e-3;  // m/s/sqrt(s), IMU 0
const double kScale[4] = {1.0, 1.2, 0.8, 1.5};  // each IMU's noise relative to IMU 0

ClusterDescription squareCluster() {
  ClusterDescription c;
  const double p[4][2] = {{0.005, 0.005}, {-0.005, 0.005}, {-0.005, -0.005}, {0.005, -0.005}};
  for (int i = 0; i < 4; ++i) {
    ImuDescription d;
    d.id = i;
    d.positionM = {p[i][0], p[i][1], 0};
    d.calibration = ImuCalibration{};
    c.imus.push_back(d);
  }
  c.rateHz = kRateHz;
  return c;
}

// A static board, IMU i sampled at k / rate + offsetsS[i] with white noise kScale[i] * N.
std::map<int, std::vector<BoardSample>> staticLog(const double offsetsS[4], double durationS, std::uint64_t seed) {
  std::map<int, std::vector<BoardSample>> out;
  const std::size_t n = static_cast<std::size_t>(durationS * kRateHz);
  const double dt = 1.0 / kRateHz;
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 4; ++i) {
    std::vector<double> noise[6];
    for (int c = 0; c < 6; ++c) noise[c] = whiteNoise(n, dt, kScale[i] * (c < 3 ? kGyroWhite : kAccelWhite), rng);
    std::vector<BoardSample>& s = out[i];
    s.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      s[k].time = GpsTime(1400000000, 0.0) + (static_cast<double>(k) * dt + offsetsS[i]);
      s[k].gyro = {noise[0][k], noise[1][k], noise[2][k]};
      s[k].accel = Eigen::Vector3d(noise[3][k], noise[4][k], 9.80665 + noise[5][k]);
      s[k].rawGyro = s[k].gyro;  // white noise never repeats: no stuck runs
      s[k].rawAccel = s[k].accel;
    }
  }
  return out;
}

struct Measured {
  double fusedRatio[2][3];     // written white / true white of the fused signal, [sensor][axis]
  double uncorrected[2][3];    // the same read from the same curves as before (b = 0)
  double imuRatio[4][2];       // per-IMU estimated sigma / true sigma (axis mean of the variance)
  double weight[4][2];         // weight / the inverse-variance weight of the true noise
};

Measured measure(const double offsetsS[4], double durationS = 600.0, std::uint64_t seed = 7) {
  WarningLog w;
  w.setSink(nullptr);
  FusionOptions o;
  o.faultDetection = false;  // white noise only: nothing to exclude
  const FusionResult r = ClusterFusion(squareCluster(), o).fuse(staticLog(offsetsS, durationS, seed), w);
  const std::vector<StaticInterval> whole = {StaticInterval{0, r.epochs.size()}};
  const std::vector<AllanSeries> series = analyseCluster(r, whole, kRateHz);
  const ImuNoiseModel m = clusterNoiseModel(series, r, kRateHz, whole);
  Measured out{};
  double invSum = 0;
  for (int i = 0; i < 4; ++i) invSum += 1.0 / (kScale[i] * kScale[i]);
  for (int sensor = 0; sensor < 2; ++sensor) {
    const double n0 = sensor == 0 ? kGyroWhite : kAccelWhite;
    const std::map<int, double>& weight = sensor == 0 ? r.gyroWeight : r.accelWeight;
    double truthSq = 0;
    for (int i = 0; i < 4; ++i) {
      const double ni = kScale[i] * n0;
      truthSq += weight.at(i) * weight.at(i) * ni * ni;
      const ImuNoiseEstimate& e = r.noise.at(i);
      const double var = (sensor == 0 ? e.gyroVariance : e.accelVariance).mean();
      out.imuRatio[i][sensor] = std::sqrt(var / kRateHz) / ni;  // per-sample variance = N^2 rate
      out.weight[i][sensor] = weight.at(i) / (1.0 / (kScale[i] * kScale[i]) / invSum);
    }
    for (int axis = 0; axis < 3; ++axis)
      out.fusedRatio[sensor][axis] = (sensor == 0 ? m.gyroWhite : m.accelWhite)[axis] / std::sqrt(truthSq);
    for (const AllanSeries& a : series)
      if (a.imu == "cluster" && a.sensor == (sensor == 0 ? "gyro" : "accel"))
        out.uncorrected[sensor][a.axis] = extractAllanParameters(a.curve, a.samples).white / std::sqrt(truthSq);
  }
  return out;
}

double meanOf(const double (&v)[2][3]) {
  double sum = 0;
  for (const auto& row : v)
    for (double x : row) sum += x;
  return sum / 6.0;
}

// The formulas of interpolation_noise.h on one long white record interpolated at fraction u.
TEST(InterpolationNoise, DifferenceAndAllanFactorsOfInterpolatedWhiteNoise) {
  const double dt = 0.01, density = 1e-3;
  std::mt19937_64 rng(3);
  const std::vector<double> y = whiteNoise(400000, dt, density, rng);
  for (double u : {0.1, 0.5, 0.9}) {
    std::vector<double> z(y.size() - 1);
    for (std::size_t k = 0; k + 1 < y.size(); ++k) z[k] = (1.0 - u) * y[k] + u * y[k + 1];
    const double b = interpolationMix(std::vector<double>(z.size(), u), std::vector<std::uint8_t>(z.size(), 1));
    EXPECT_NEAR(b, u * (1.0 - u), 1e-12);
    // Per-sample variance N^2 / dt; MAD-based estimates scatter ~0.4 % on this record.
    const double readDiff = robustDifferenceVariance(z) / (density * density / dt);
    std::printf("u = %.1f: differences read %.4f (formula %.4f)", u, readDiff, differenceVarianceFactor(b));
    EXPECT_NEAR(readDiff / differenceVarianceFactor(b), 1.0, 0.02);
    for (long m : {1L, 2L, 5L, 20L}) {
      const double read = overlappingAllanVariance(z, dt, m) * (m * dt) / (density * density);
      std::printf(", Allan m = %ld %.4f (%.4f)", m, read, allanWhiteFactor(b, m));
      EXPECT_NEAR(read / allanWhiteFactor(b, m), 1.0, 0.02) << "u " << u << " m " << m;
    }
    std::printf("\n");
  }
}

// The requirement: the written white noise within 3 % of the fused signal's at 0, 1, 5 ms.
TEST(ResampleNoise, FusedNoiseModelMatchesTheTruthAtZeroOneAndFiveMs) {
  for (double offset : {0.0, 1e-3, 5e-3}) {
    const double offsets[4] = {offset, offset, offset, offset};
    const Measured m = measure(offsets);
    for (int sensor = 0; sensor < 2; ++sensor) {
      std::printf("offset %.0f ms %s: written white / truth %.4f %.4f %.4f\n", offset * 1e3, sensor ? "accel" : "gyro",
                  m.fusedRatio[sensor][0], m.fusedRatio[sensor][1], m.fusedRatio[sensor][2]);
      for (int axis = 0; axis < 3; ++axis)
        EXPECT_NEAR(m.fusedRatio[sensor][axis], 1.0, 0.03) << offset * 1e3 << " ms, sensor " << sensor << " axis " << axis;
    }
    // Six axes: the statistical scatter of their mean is ~0.2 %.
    EXPECT_NEAR(meanOf(m.fusedRatio), 1.0, 0.01) << offset * 1e3 << " ms";
  }
}

// What the old reading gave on the same curves: ~6 % low at 1 ms (the 3 % test above fails it).
TEST(ResampleNoise, UncorrectedFitReadsLowAtOneMs) {
  const double offsets[4] = {1e-3, 1e-3, 1e-3, 1e-3};
  const Measured m = measure(offsets);
  std::printf("1 ms, read without the interpolation: gyro %.4f %.4f %.4f accel %.4f %.4f %.4f of the truth\n",
              m.uncorrected[0][0], m.uncorrected[0][1], m.uncorrected[0][2], m.uncorrected[1][0], m.uncorrected[1][1],
              m.uncorrected[1][2]);
  for (const auto& row : m.uncorrected)
    for (double x : row) EXPECT_LT(x, 0.97);
  EXPECT_NEAR(meanOf(m.uncorrected), 0.944, 0.01);
}

// Per-IMU noise and weights at mixed offsets (0, 1, 2.5, 5 ms): before, the 5 ms IMU read half its
// sigma and got twice its weight.
TEST(ResampleNoise, PerImuNoiseAndWeightsAreUnbiasedByTheOffset) {
  const double offsets[4] = {0.0, 1e-3, 2.5e-3, 5e-3};
  const Measured m = measure(offsets);
  for (int sensor = 0; sensor < 2; ++sensor) {
    for (int i = 0; i < 4; ++i) {
      std::printf("IMU %d (%.1f ms) %s: sigma / truth %.4f, weight / ideal %.4f\n", i, offsets[i] * 1e3,
                  sensor ? "accel" : "gyro", m.imuRatio[i][sensor], m.weight[i][sensor]);
      // One IMU's axis-mean variance scatters ~0.5 % (sigma), its weight ~1 %.
      EXPECT_NEAR(m.imuRatio[i][sensor], 1.0, 0.03) << "IMU " << i << " sensor " << sensor;
      EXPECT_NEAR(m.weight[i][sensor], 1.0, 0.05) << "IMU " << i << " sensor " << sensor;
    }
    for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(m.fusedRatio[sensor][axis], 1.0, 0.03);
  }
}

}  // namespace
}  // namespace slipguard::imu
