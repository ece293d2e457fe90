// Validated ambiguity resolution: full fixing of a well-determined set, refusal of an
// ill-determined one, partial fixing that drops exactly the planted poorly-determined
// ambiguities, wide-lane-first on a simulated dual-frequency short-session RTK problem, timing
// at n = 200, and bad input.
#include "slipguard/gnss/ambiguity_resolution.h"
#include "random_covariance.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/lambda.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace slipguard::gnss {
namespace {

using test::randomOrthogonal;

/// Correlated covariance with eigenvalues uniform in [lo, hi].
Eigen::MatrixXd covarianceWithSpectrum(int n, double lo, double hi, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd lambda(n);
  for (int i = 0; i < n; ++i) lambda(i) = u(rng);
  const Eigen::MatrixXd U = randomOrthogonal(n, rng);
  const Eigen::MatrixXd Q = U * lambda.asDiagonal() * U.transpose();
  return 0.5 * (Q + Q.transpose());
}

Eigen::VectorXd randomIntegers(int n, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> u(-60, 60);
  Eigen::VectorXd z(n);
  for (int i = 0; i < n; ++i) z(i) = u(rng);
  return z;
}

/// truth + e, e ~ N(0, Q).
Eigen::VectorXd sampleFloat(const Eigen::VectorXd& truth, const Eigen::MatrixXd& Q, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::VectorXd e(truth.size());
  for (Eigen::Index i = 0; i < e.size(); ++i) e(i) = g(rng);
  const Eigen::MatrixXd C = Q.llt().matrixL();
  return truth + C * e;
}

std::vector<int> range(int n) {
  std::vector<int> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

Eigen::VectorXd pick(const Eigen::VectorXd& v, const std::vector<int>& idx) {
  Eigen::VectorXd out(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) out(i) = v(idx[i]);
  return out;
}

TEST(AmbiguityResolutionTest, FixesWellDeterminedSet) {
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937_64 rng(10 + seed);
    const int n = 8 + seed;
    const Eigen::MatrixXd Q = covarianceWithSpectrum(n, 0.0005, 0.01, rng);
    const Eigen::VectorXd truth = randomIntegers(n, rng);
    const Eigen::VectorXd a = sampleFloat(truth, Q, rng);
    const AmbiguityResolution r = resolveAmbiguities(a, Q);
    ASSERT_TRUE(r.fixed) << "seed " << seed << ": " << r.reason;
    EXPECT_EQ(r.fixedIndices, range(n));
    EXPECT_EQ(r.integers, truth) << "seed " << seed;
    EXPECT_EQ(r.attempts, 1);
    EXPECT_TRUE(r.reason.empty());
    EXPECT_GT(r.ratio, 3.0);
    EXPECT_GT(r.successRate, 0.999);
    EXPECT_NEAR(r.successRate, bootstrappingSuccessRate(Q), 1e-15);
  }
}

TEST(AmbiguityResolutionTest, RefusesIllDeterminedSet) {
  for (int seed = 0; seed < 10; ++seed) {
    std::mt19937_64 rng(100 + seed);
    const Eigen::MatrixXd Q = covarianceWithSpectrum(6, 0.5, 2.0, rng);
    const Eigen::VectorXd truth = randomIntegers(6, rng);
    const AmbiguityResolution r = resolveAmbiguities(sampleFloat(truth, Q, rng), Q);
    EXPECT_FALSE(r.fixed);
    EXPECT_TRUE(r.fixedIndices.empty());
    EXPECT_EQ(r.integers.size(), 0);
    EXPECT_EQ(r.attempts, 3);  // 6, 5, 4 ambiguities
    EXPECT_FALSE(r.reason.empty());
    EXPECT_NE(r.reason.find("success rate"), std::string::npos) << r.reason;
    EXPECT_LT(r.successRate, 0.999);
  }
}

TEST(AmbiguityResolutionTest, RatioTestRefusesAmbiguousFloat) {
  // Precise (success rate ~1) but the float sits half-way between two integers: ratio 1.
  const Eigen::MatrixXd Q = 0.01 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::Vector4d a(3.5, -2.0, 7.0, 1.0);
  const AmbiguityResolution r = resolveAmbiguities(a, Q);
  EXPECT_FALSE(r.fixed);
  EXPECT_EQ(r.attempts, 1);
  EXPECT_NEAR(r.ratio, 1.0, 1e-12);
  EXPECT_GT(r.successRate, 0.999);
  EXPECT_NE(r.reason.find("ratio"), std::string::npos);
  // With that float moved to 3.2 the ratio is (0.8^2 / 0.2^2) = 16 > 3.
  const AmbiguityResolution ok = resolveAmbiguities(Eigen::Vector4d(3.2, -2.0, 7.0, 1.0), Q);
  ASSERT_TRUE(ok.fixed);
  EXPECT_NEAR(ok.ratio, 16.0, 1e-9);
  EXPECT_EQ(ok.integers, Eigen::Vector4d(3, -2, 7, 1));
}

TEST(AmbiguityResolutionTest, TooFewAmbiguitiesIsNotAnError) {
  const Eigen::MatrixXd Q = 0.001 * Eigen::MatrixXd::Identity(3, 3);
  const AmbiguityResolution r = resolveAmbiguities(Eigen::Vector3d(1, 2, 3), Q);
  EXPECT_FALSE(r.fixed);
  EXPECT_EQ(r.attempts, 0);
  EXPECT_FALSE(r.reason.empty());
  AmbiguityResolutionOptions three;
  three.minFixed = 3;
  EXPECT_TRUE(resolveAmbiguities(Eigen::Vector3d(1, 2, 3), Q, three).fixed);
}

TEST(AmbiguityResolutionTest, PartialFixingDropsExactlyThePlantedAmbiguities) {
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937_64 rng(300 + seed);
    const int n = 12;
    Eigen::MatrixXd Q = covarianceWithSpectrum(n, 0.0005, 0.005, rng);
    const std::vector<int> planted{3, 8, 10};
    for (int i : planted) Q(i, i) += 2.0 + i;  // sigma 2.2 .. 3.5 cycles: new arcs, say
    const Eigen::VectorXd truth = randomIntegers(n, rng);
    const Eigen::VectorXd a = sampleFloat(truth, Q, rng);
    const AmbiguityResolution r = resolveAmbiguities(a, Q);
    ASSERT_TRUE(r.fixed) << "seed " << seed << ": " << r.reason;
    std::vector<int> expected;
    for (int i = 0; i < n; ++i)
      if (std::find(planted.begin(), planted.end(), i) == planted.end()) expected.push_back(i);
    EXPECT_EQ(r.fixedIndices, expected) << "seed " << seed;
    EXPECT_EQ(r.attempts, 4) << "seed " << seed;  // 12, 11, 10 fail; 9 validates
    EXPECT_EQ(r.integers, pick(truth, expected)) << "seed " << seed;
  }
}

// ---- Dual-frequency short-session RTK simulation --------------------------------------------

constexpr double kC = 299792458.0;
constexpr double kLambda1 = kC / 1575.42e6;
constexpr double kLambda2 = kC / 1227.60e6;

struct DualFrequencyProblem {
  Eigen::MatrixXd Q;  // 2m x 2m: [N1 (m) | N2 (m)], cycles
  std::vector<std::pair<int, int>> pairs;
};

/// Static short baseline, m+1 satellites (reference = index 0), K epochs `dt` s apart; DD code
/// and phase on L1 and L2, undifferenced sigmas sigmaCode, sigmaPhase (m), no ionosphere.
/// Unknowns: baseline (3), N1 (m), N2 (m). Q = the ambiguity block of the normal-matrix inverse.
DualFrequencyProblem simulateDualFrequency(int m, int epochs, double dt, double sigmaCode, double sigmaPhase,
                                           std::mt19937_64& rng) {
  std::uniform_real_distribution<double> el(15.0, 85.0), az(0.0, 360.0), rate(-0.008, 0.008);
  const double deg = 3.14159265358979323846 / 180.0;
  const int s = m + 1;
  std::vector<double> e0(s), a0(s), de(s), da(s);
  for (int i = 0; i < s; ++i) {
    e0[i] = el(rng) * deg;
    a0[i] = az(rng) * deg;
    de[i] = rate(rng) * deg;  // deg/s: ~0.5 deg/min like GPS
    da[i] = rate(rng) * deg;
  }
  e0[0] = 80.0 * deg;  // highest satellite as reference
  const int u = 3 + 2 * m;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(u, u);
  // DD of single differences: covariance 2 sigma^2 (I + 1 1^T).
  const Eigen::MatrixXd ddShape = 2.0 * (Eigen::MatrixXd::Identity(m, m) + Eigen::MatrixXd::Ones(m, m));
  const Eigen::MatrixXd ddInfo = ddShape.inverse();
  for (int k = 0; k < epochs; ++k) {
    Eigen::MatrixXd los(s, 3);
    for (int i = 0; i < s; ++i) {
      const double e = e0[i] + de[i] * k * dt, a = a0[i] + da[i] * k * dt;
      los.row(i) << std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e);
    }
    Eigen::MatrixXd G(m, 3);
    for (int i = 0; i < m; ++i) G.row(i) = -(los.row(i + 1) - los.row(0));
    for (int obs = 0; obs < 4; ++obs) {  // P1, P2, L1, L2
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, u);
      A.leftCols(3) = G;
      if (obs == 2) A.block(0, 3, m, m) = kLambda1 * Eigen::MatrixXd::Identity(m, m);
      if (obs == 3) A.block(0, 3 + m, m, m) = kLambda2 * Eigen::MatrixXd::Identity(m, m);
      const double sigma = obs < 2 ? sigmaCode : sigmaPhase;
      N += A.transpose() * ddInfo * A / (sigma * sigma);
    }
  }
  const Eigen::MatrixXd Qx = N.inverse();
  DualFrequencyProblem p;
  p.Q = Qx.block(3, 3, 2 * m, 2 * m);
  p.Q = 0.5 * (p.Q + p.Q.transpose());
  for (int i = 0; i < m; ++i) p.pairs.emplace_back(i, m + i);
  return p;
}

TEST(AmbiguityResolutionTest, WideLaneFirstFixesDualFrequencyShortSession) {
  int fixedAll = 0;
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937_64 rng(700 + seed);
    const int m = 8;
    // 10 epochs over 4.5 min, 0.3 m code, 3 mm phase: the L1/L2 floats are metres off, but the
    // 86 cm wide lanes are determined by the code to a fraction of a cycle.
    const DualFrequencyProblem p = simulateDualFrequency(m, 10, 30.0, 0.3, 0.003, rng);
    const Eigen::VectorXd truth = randomIntegers(2 * m, rng);
    const Eigen::VectorXd a = sampleFloat(truth, p.Q, rng);
    const WideLaneFirstResolution r = resolveWideLaneFirst(a, p.Q, p.pairs);
    ASSERT_TRUE(r.wideLane.fixed) << "seed " << seed << ": " << r.wideLane.reason;
    EXPECT_EQ(r.wideLanesFixed, static_cast<int>(r.wideLane.fixedIndices.size()));
    // Wide lanes that were fixed are the true ones.
    for (size_t k = 0; k < r.wideLane.fixedIndices.size(); ++k) {
      const auto [i1, i2] = p.pairs[r.wideLane.fixedIndices[k]];
      EXPECT_EQ(r.wideLane.integers(k), truth(i1) - truth(i2)) << "seed " << seed;
    }
    ASSERT_TRUE(r.final.fixed) << "seed " << seed << ": " << r.final.reason;
    EXPECT_TRUE(std::is_sorted(r.final.fixedIndices.begin(), r.final.fixedIndices.end()));
    EXPECT_EQ(r.final.integers, pick(truth, r.final.fixedIndices)) << "seed " << seed;
    if (r.wideLanesFixed == m && r.final.fixedIndices == range(2 * m)) ++fixedAll;
  }
  EXPECT_EQ(fixedAll, 20);
}

TEST(AmbiguityResolutionTest, WideLaneFirstUnpairedAmbiguitiesGoToStepTwo) {
  std::mt19937_64 rng(811);
  const int m = 8;
  const DualFrequencyProblem p = simulateDualFrequency(m, 10, 30.0, 0.3, 0.003, rng);
  const Eigen::VectorXd truth = randomIntegers(2 * m, rng);
  const Eigen::VectorXd a = sampleFloat(truth, p.Q, rng);
  std::vector<std::pair<int, int>> pairs(p.pairs.begin(), p.pairs.end() - 2);  // last two DDs unpaired
  const WideLaneFirstResolution r = resolveWideLaneFirst(a, p.Q, pairs);
  ASSERT_TRUE(r.wideLane.fixed) << r.wideLane.reason;
  EXPECT_EQ(r.wideLanesFixed, m - 2);
  ASSERT_TRUE(r.final.fixed) << r.final.reason;
  EXPECT_EQ(r.final.fixedIndices, range(2 * m));
  EXPECT_EQ(r.final.integers, truth);
}

TEST(AmbiguityResolutionTest, WideLaneFirstFallsBackWhenNoWideLaneValidates) {
  std::mt19937_64 rng(900);
  const int m = 6;
  // One epoch, 3 m code: even the wide lanes are several cycles off.
  const DualFrequencyProblem p = simulateDualFrequency(m, 1, 1.0, 3.0, 0.003, rng);
  const Eigen::VectorXd truth = randomIntegers(2 * m, rng);
  const Eigen::VectorXd a = sampleFloat(truth, p.Q, rng);
  const WideLaneFirstResolution r = resolveWideLaneFirst(a, p.Q, p.pairs);
  EXPECT_FALSE(r.wideLane.fixed);
  EXPECT_EQ(r.wideLanesFixed, 0);
  EXPECT_FALSE(r.wideLane.reason.empty());
  const AmbiguityResolution direct = resolveAmbiguities(a, p.Q);
  EXPECT_EQ(r.final.fixed, direct.fixed);
  EXPECT_EQ(r.final.attempts, direct.attempts);
  EXPECT_EQ(r.final.fixedIndices, direct.fixedIndices);
  EXPECT_FALSE(r.final.fixed);
}

/// N1 ~ sigma1^2 I and w = N1 - N2 ~ sigmaW^2 I independent: Q = [[A, A], [A, A + B]]. Given the
/// wide lanes, N1 keeps its covariance A, so P_B(wide lanes) and P_B(conditional) are known.
Eigen::MatrixXd independentWideLaneCovariance(int m, double sigma1, double sigmaW) {
  const Eigen::MatrixXd A = sigma1 * sigma1 * Eigen::MatrixXd::Identity(m, m);
  const Eigen::MatrixXd B = sigmaW * sigmaW * Eigen::MatrixXd::Identity(m, m);
  Eigen::MatrixXd Q(2 * m, 2 * m);
  Q << A, A, A, A + B;
  return Q;
}

TEST(AmbiguityResolutionTest, WideLaneFirstSuccessRateIncludesTheWideLanes) {
  // Each step alone: P_B = erf(1 / (2 sqrt(2) 0.26))^4 = 0.80; the decision is right with 0.64.
  const int m = 4;
  const Eigen::MatrixXd Q = independentWideLaneCovariance(m, 0.26, 0.26);
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < m; ++i) pairs.emplace_back(i, m + i);
  Eigen::VectorXd truth(2 * m), a(2 * m);
  truth << 3, -7, 12, 0, 1, -9, 15, 4;
  a = truth;
  a.head(m) += Eigen::Vector4d(0.1, -0.05, 0.08, 0.02);  // the float near the truth: ILS finds it
  const double stepRate = std::pow(std::erf(1.0 / (2.0 * std::sqrt(2.0) * 0.26)), m);
  AmbiguityResolutionOptions options;
  options.ratioThreshold = 0.0;
  options.minSuccessRate = 0.6;  // below 0.64: fixes
  const WideLaneFirstResolution ok = resolveWideLaneFirst(a, Q, pairs, options);
  ASSERT_TRUE(ok.final.fixed) << ok.final.reason;
  EXPECT_NEAR(ok.wideLane.successRate, stepRate, 1e-12);
  EXPECT_NEAR(ok.final.successRate, stepRate * stepRate, 1e-12);
  EXPECT_EQ(ok.final.fixedIndices, range(2 * m));
  EXPECT_EQ(ok.final.integers, truth);
  // Between 0.64 and 0.80: each step would pass on its own, the decision must not.
  options.minSuccessRate = 0.7;
  const WideLaneFirstResolution refused = resolveWideLaneFirst(a, Q, pairs, options);
  EXPECT_TRUE(refused.wideLane.fixed);
  EXPECT_FALSE(refused.final.fixed);
  EXPECT_NEAR(refused.final.successRate, stepRate * stepRate, 1e-12);
  EXPECT_NE(refused.final.reason.find("wide lane(s) of success rate"), std::string::npos) << refused.final.reason;
}

TEST(AmbiguityResolutionTest, WideLaneFirstRejectsBadPairs) {
  const Eigen::MatrixXd Q = 0.01 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::Vector4d a(1, 2, 3, 4);
  EXPECT_THROW(resolveWideLaneFirst(a, Q, {{0, 4}}), Error);
  EXPECT_THROW(resolveWideLaneFirst(a, Q, {{-1, 2}}), Error);
  EXPECT_THROW(resolveWideLaneFirst(a, Q, {{0, 1}, {1, 2}}), Error);
  EXPECT_THROW(resolveWideLaneFirst(a, Q, {{2, 2}}), Error);
}

TEST(AmbiguityResolutionTest, RejectsBadInput) {
  const Eigen::MatrixXd Q = 0.01 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::Vector4d a(1, 2, 3, 4);
  EXPECT_THROW(resolveAmbiguities(Eigen::Vector3d(1, 2, 3), Q), Error);
  EXPECT_THROW(resolveAmbiguities(a, Eigen::MatrixXd::Identity(4, 3)), Error);
  Eigen::MatrixXd notPd = Q;
  notPd(1, 1) = -0.01;
  EXPECT_THROW(resolveAmbiguities(a, notPd), Error);
  Eigen::MatrixXd nanQ = Q;
  nanQ(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(resolveAmbiguities(a, nanQ), Error);
  Eigen::Vector4d nanA = a;
  nanA(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(resolveAmbiguities(nanA, Q), Error);
  EXPECT_THROW(resolveWideLaneFirst(nanA, Q, {{0, 1}}), Error);
  EXPECT_THROW(resolveWideLaneFirst(a, notPd, {{0, 1}}), Error);
}

/// GNSS-like covariance of n ambiguities: a few common-mode (geometry) directions plus noise.
Eigen::MatrixXd gnssLikeCovariance(int n, double noise, double common, std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd B(n, 6);
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < n; ++i) B(i, j) = g(rng);
  return noise * Eigen::MatrixXd::Identity(n, n) + common * B * B.transpose();
}

TEST(AmbiguityResolutionTest, Timing200) {
  using Clock = std::chrono::steady_clock;
  const int n = 200;
  {
    std::mt19937_64 rng(2024);
    const Eigen::MatrixXd Q = gnssLikeCovariance(n, 0.0004, 0.01, rng);
    const Eigen::VectorXd truth = randomIntegers(n, rng);
    const Eigen::VectorXd a = sampleFloat(truth, Q, rng);
    const auto t0 = Clock::now();
    const AmbiguityResolution r = resolveAmbiguities(a, Q);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    std::cout << "[timing] resolveAmbiguities n=200 well-conditioned: " << ms << " ms, " << r.attempts
              << " attempt(s)\n";
    ASSERT_TRUE(r.fixed) << r.reason;
    EXPECT_EQ(r.attempts, 1);
    EXPECT_EQ(r.integers, truth);
  }
  {
    std::mt19937_64 rng(2025);
    Eigen::MatrixXd Q = gnssLikeCovariance(n, 0.0004, 0.01, rng);
    std::vector<int> planted;
    for (int i = 3; i < n; i += 5) planted.push_back(i);  // 40 of 200 poorly determined
    for (size_t k = 0; k < planted.size(); ++k) Q(planted[k], planted[k]) += 1.0 + 0.05 * k;
    const Eigen::VectorXd truth = randomIntegers(n, rng);
    const Eigen::VectorXd a = sampleFloat(truth, Q, rng);
    const auto t0 = Clock::now();
    const AmbiguityResolution r = resolveAmbiguities(a, Q);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    std::cout << "[timing] resolveAmbiguities n=200 with 40 ill-determined: " << ms << " ms, " << r.attempts
              << " attempt(s)\n";
    ASSERT_TRUE(r.fixed) << r.reason;
    std::vector<int> expected;
    for (int i = 0; i < n; ++i)
      if (std::find(planted.begin(), planted.end(), i) == planted.end()) expected.push_back(i);
    EXPECT_EQ(r.fixedIndices, expected);
    // 40 dropped one at a time (doubling starts after 64).
    EXPECT_EQ(r.attempts, 41);
    EXPECT_EQ(r.integers, pick(truth, expected));
  }
  {
    // 100 of 200 poorly determined: past 64 single drops the number dropped doubles (128
    // validates) and the bisection comes back to exactly the 100 planted.
    std::mt19937_64 rng(2026);
    Eigen::MatrixXd Q = gnssLikeCovariance(n, 0.0004, 0.01, rng);
    std::vector<int> planted;
    for (int i = 1; i < n; i += 2) planted.push_back(i);
    for (size_t k = 0; k < planted.size(); ++k) Q(planted[k], planted[k]) += 1.0 + 0.02 * k;
    const Eigen::VectorXd truth = randomIntegers(n, rng);
    const Eigen::VectorXd a = sampleFloat(truth, Q, rng);
    const AmbiguityResolution r = resolveAmbiguities(a, Q);
    std::cout << "[timing] resolveAmbiguities n=200 with 100 ill-determined: " << r.attempts << " attempt(s)\n";
    ASSERT_TRUE(r.fixed) << r.reason;
    std::vector<int> expected;
    for (int i = 0; i < n; i += 2) expected.push_back(i);
    EXPECT_EQ(r.fixedIndices, expected);
    EXPECT_EQ(r.attempts, 65 + 1 + 6);  // 0..64, 128, then 96 112 104 100 98 99
    EXPECT_EQ(r.integers, pick(truth, expected));
  }
}

}  // namespace
}  // namespace slipguard::gnss
