// Monte-Carlo of validated integer fixing: does the bootstrapping success rate P_B that a
// decision reports predict how often its integers are wrong?
//
// Each trial: a DD ambiguity covariance Q from a simulated kinematic short-baseline geometry
// (simulated_dd_covariance.h; 6-20 DDs, one or two bands, 3-10 epochs at 1 Hz), scaled so that
// the P_B of the decision on the whole set (wide lanes first on two bands) is a target drawn
// log-uniformly in failure rate (1e-3 .. 0.7); floats a = z + e, e ~ N(0, f Q) with f = 1
// (calibrated) or 2 (the resolver told half the variance); then the project's resolution with
// minSuccessRate 0.5 (partial fixing below it) and the ratio test off (threshold 0) or at its
// default 3. Every validated decision adds its predicted failure 1 - P_B of the fixed subset
// and whether any fixed integer is wrong; sum(1 - P_B) is the number of wrong decisions P_B
// predicts. It is exact for integer bootstrapping (checked on the same subsets) and a bound
// for ILS, which fails less; the ratio test refuses the doubtful floats, so with it fewer still.
#include "slipguard/gnss/ambiguity_resolution.h"
#include "simulated_dd_covariance.h"

#include "slipguard/gnss/lambda.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace slipguard::gnss {
namespace {

using test::SimulatedDdGeometry;

/// Predicted (sum of 1 - P_B) and observed wrong decisions, in total and per predicted-failure
/// bin; beside the resolver's (ILS) failures, those of integer bootstrapping on the same subsets,
/// whose exact success rate P_B is: that column checks P_B itself.
class FailureTally {
 public:
  static constexpr std::array<double, 4> kEdges{0.0, 0.01, 0.1, 1.0};

  /// bootstrappingWrong: -1 where not checked (the two wide-lane steps are not one LAMBDA problem).
  void add(double predictedFailure, bool wrong, int bootstrappingWrong) {
    std::size_t bin = 0;
    while (bin + 2 < kEdges.size() && predictedFailure >= kEdges[bin + 1]) ++bin;
    for (Bin* b : {&bins_[bin], &total_}) {
      ++b->decisions;
      b->predicted += predictedFailure;
      b->observed += wrong ? 1 : 0;
      b->bootstrapping += bootstrappingWrong > 0 ? 1 : 0;
      b->bootstrapped += bootstrappingWrong >= 0 ? 1 : 0;
    }
  }
  void refuse() { ++refused_; }

  int decisions() const { return total_.decisions; }
  double predicted() const { return total_.predicted; }
  int observed() const { return total_.observed; }
  int bootstrappingObserved() const { return total_.bootstrapping; }
  /// Predicted and observed of the bin [kEdges[b], kEdges[b + 1]).
  double predicted(std::size_t b) const { return bins_[b].predicted; }
  int observed(std::size_t b) const { return bins_[b].observed; }

  void print(const std::string& name) const {
    std::printf("[monte-carlo] %s: %d decisions validated, %d refused\n", name.c_str(), total_.decisions, refused_);
    std::printf("[monte-carlo]   %-10s %9s %10s %9s %8s %13s\n", "1 - P_B", "decisions", "predicted", "observed",
                "obs/pred", "bootstrapping");
    for (std::size_t b = 0; b + 1 < kEdges.size(); ++b) {
      char label[32];
      std::snprintf(label, sizeof label, "%g-%g %%", 100 * kEdges[b], 100 * kEdges[b + 1]);
      row(label, bins_[b]);
    }
    row("all", total_);
  }

 private:
  struct Bin {
    int decisions = 0, observed = 0, bootstrapping = 0, bootstrapped = 0;
    double predicted = 0.0;
  };
  static void row(const char* label, const Bin& b) {
    const std::string bootstrapping = b.bootstrapped > 0 ? std::to_string(b.bootstrapping) : "-";
    std::printf("[monte-carlo]   %-10s %9d %10.1f %9d %8.2f %13s\n", label, b.decisions, b.predicted, b.observed,
                b.predicted > 0 ? b.observed / b.predicted : 0.0, bootstrapping.c_str());
  }
  std::array<Bin, kEdges.size() - 1> bins_;
  Bin total_;
  int refused_ = 0;
};

/// Whether integer bootstrapping (sequential conditional rounding on the LAMBDA decorrelation,
/// L^T D L convention of lambda.h: z_i| = zhat_i - sum_{j>i} l_ji (z_j| - z_j)) misses the truth.
bool bootstrappingFails(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q, const Eigen::VectorXd& truth) {
  const Decorrelation d = decorrelate(Q);
  const Eigen::VectorXd zhat = d.Z.transpose() * a, zTrue = d.Z.transpose() * truth;
  const Eigen::Index n = a.size();
  Eigen::VectorXd residual(n);
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    const Eigen::Index tail = n - k - 1;
    const double conditional = zhat(k) - (tail > 0 ? d.L.col(k).tail(tail).dot(residual.tail(tail)) : 0.0);
    const double z = std::round(conditional);
    if (z != std::round(zTrue(k))) return true;
    residual(k) = conditional - z;
  }
  return false;
}

Eigen::VectorXd pick(const Eigen::VectorXd& v, const std::vector<int>& idx) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(idx.size()));
  for (std::size_t i = 0; i < idx.size(); ++i) out(static_cast<Eigen::Index>(i)) = v(idx[i]);
  return out;
}

Eigen::MatrixXd pick(const Eigen::MatrixXd& m, const std::vector<int>& idx) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(idx.size()), static_cast<Eigen::Index>(idx.size()));
  for (std::size_t j = 0; j < idx.size(); ++j)
    for (std::size_t i = 0; i < idx.size(); ++i)
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = m(idx[i], idx[j]);
  return out;
}

constexpr double kCodeToPhase = 100.0;  // 30 cm code beside 3 mm carrier

struct MonteCarloCase {
  int bands = 1;                    // 1: resolveAmbiguities; 2: resolveWideLaneFirst
  double ratioThreshold = 0.0;      // 0: no ratio test
  double trueVarianceFactor = 1.0;  // the floats' real covariance is this times the Q given
  int geometries = 1000, drawsPerGeometry = 5;
  unsigned long long seed = 1;
};

/// P_B of the decision the resolver would make on all of Q: the whole set, or with wide lanes
/// first (all of them, then the L1 ambiguities given them) P_B(W Q W^T) x P_B(Q_c of the L1).
double wholeSetSuccessRate(const Eigen::MatrixXd& Q, const std::vector<std::pair<int, int>>& pairs) {
  if (pairs.empty()) return bootstrappingSuccessRate(Q);
  const Eigen::Index m = static_cast<Eigen::Index>(pairs.size());
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(m, Q.rows());
  std::vector<int> first;
  for (Eigen::Index p = 0; p < m; ++p) {
    W(p, pairs[p].first) = 1.0;
    W(p, pairs[p].second) = -1.0;
    first.push_back(pairs[p].first);
  }
  const Eigen::MatrixXd Qww = W * Q * W.transpose(), Qaw = Q * W.transpose();
  const Eigen::MatrixXd Qc = pick(Eigen::MatrixXd(Q - Qaw * Qww.ldlt().solve(Qaw.transpose())), first);
  return bootstrappingSuccessRate(Eigen::MatrixXd(0.5 * (Qww + Qww.transpose()))) *
         bootstrappingSuccessRate(Eigen::MatrixXd(0.5 * (Qc + Qc.transpose())));
}

/// The scale s at which that success rate of s Q0 is `target` (it falls as s grows). The
/// simulation's white noise alone would fix most sets at once (single-epoch carrier-only fixing
/// with 10+ satellites works on paper); s stands for what real data add: multipath, residual
/// atmosphere, a few epochs fewer.
double scaleFor(const Eigen::MatrixXd& Q0, const std::vector<std::pair<int, int>>& pairs, double target) {
  double lo = std::log(1e-3), hi = std::log(1e4);
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (wholeSetSuccessRate(std::exp(mid) * Q0, pairs) > target) lo = mid;
    else hi = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

FailureTally runMonteCarlo(const MonteCarloCase& c) {
  std::mt19937_64 rng(c.seed);
  std::uniform_int_distribution<int> satellites(c.bands == 1 ? 7 : 5, c.bands == 1 ? 21 : 11), epochs(3, 10),
      integer(-60, 60);
  std::uniform_real_distribution<double> logFailure(std::log(1e-3), std::log(0.7));
  std::normal_distribution<double> gauss;
  AmbiguityResolutionOptions options;
  options.ratioThreshold = c.ratioThreshold;
  options.minSuccessRate = 0.5;
  FailureTally tally;
  for (int trial = 0; trial < c.geometries; ++trial) {
    const SimulatedDdGeometry geometry(satellites(rng), c.bands, epochs(rng), 1.0, rng);
    const double target = 1.0 - std::exp(logFailure(rng));
    const Eigen::MatrixXd Q0 = geometry.ambiguityCovariance(kCodeToPhase);
    const Eigen::MatrixXd Q = scaleFor(Q0, geometry.wideLanePairs(), target) * Q0;
    const Eigen::MatrixXd C = Q.llt().matrixL();
    const int n = geometry.ambiguities();
    for (int draw = 0; draw < c.drawsPerGeometry; ++draw) {
      Eigen::VectorXd z(n), e(n);
      for (int i = 0; i < n; ++i) z(i) = integer(rng);
      for (int i = 0; i < n; ++i) e(i) = gauss(rng);
      const Eigen::VectorXd a = z + std::sqrt(c.trueVarianceFactor) * (C * e);
      AmbiguityResolution r;
      if (c.bands == 1) {
        r = resolveAmbiguities(a, Q, options);
      } else {
        r = resolveWideLaneFirst(a, Q, geometry.wideLanePairs(), options).final;
      }
      if (!r.fixed) {
        tally.refuse();
        continue;
      }
      const Eigen::VectorXd zFixed = pick(z, r.fixedIndices);
      // Bootstrapping of the same subset, where it is one LAMBDA problem (not the two wide-lane steps).
      const int bootstrapWrong =
          c.bands == 1 ? bootstrappingFails(pick(a, r.fixedIndices), pick(Q, r.fixedIndices), zFixed) : -1;
      tally.add(1.0 - r.successRate, r.integers != zFixed, bootstrapWrong);
    }
  }
  return tally;
}

// Measured (seeds below, 5000 floats per case): the table each case prints; the figures are in
// README.md beside "bootstrapping success rate".

TEST(FixingMonteCarlo, SingleBandWithoutRatioTestFailsAtMostAsPredicted) {
  const FailureTally t = runMonteCarlo({1, 0.0, 1.0, 1000, 5, 2201});
  t.print("L1, no ratio test");
  ASSERT_GE(t.decisions(), 200);
  // P_B is the exact success rate of bootstrapping: its failures match within the noise (3 sigma).
  EXPECT_NEAR(t.bootstrappingObserved(), t.predicted(), 3.0 * std::sqrt(t.predicted()));
  // ILS (the resolver) does better than its lower bound P_B: measured 197 against 369.5 (0.53;
  // 0.31 in the 1-10 % bin): within a factor of 2 in total, with a margin for noise below it.
  EXPECT_LE(t.observed(), t.predicted());
  EXPECT_GE(t.observed(), 0.4 * t.predicted());
}

TEST(FixingMonteCarlo, SingleBandWithRatioTestFailsLessThanPredicted) {
  const FailureTally t = runMonteCarlo({1, 3.0, 1.0, 1000, 5, 2201});
  t.print("L1, ratio test 3");
  ASSERT_GE(t.decisions(), 200);
  // The ratio test refuses the floats between two integers: measured 28 against 106.5 (0.26).
  EXPECT_LE(t.observed(), 0.5 * t.predicted());
}

TEST(FixingMonteCarlo, WideLaneFirstWithoutRatioTestFailsAsPredicted) {
  const FailureTally t = runMonteCarlo({2, 0.0, 1.0, 1000, 5, 2202});
  t.print("L1+L2 wide lane first, no ratio test");
  ASSERT_GE(t.decisions(), 200);
  // Measured 375 against 455.3 (0.82); 0.78 and 0.82 in the bins with 50+ predicted. (With the
  // wide lanes' P_B left out of the decision's, 377 against 52.7.)
  EXPECT_LE(t.observed(), 2.0 * t.predicted());
  EXPECT_GE(t.observed(), 0.5 * t.predicted());
  for (std::size_t b = 0; b + 1 < FailureTally::kEdges.size(); ++b) {
    if (t.predicted(b) < 50.0) continue;  // too few to tell a factor of 2 from the noise
    EXPECT_LE(t.observed(b), 2.0 * t.predicted(b)) << "bin " << b;
    EXPECT_GE(t.observed(b), 0.5 * t.predicted(b)) << "bin " << b;
  }
}

TEST(FixingMonteCarlo, WideLaneFirstWithRatioTestFailsLessThanPredicted) {
  const FailureTally t = runMonteCarlo({2, 3.0, 1.0, 1000, 5, 2202});
  t.print("L1+L2 wide lane first, ratio test 3");
  ASSERT_GE(t.decisions(), 200);
  // Measured 9 against 169.1 (0.05).
  EXPECT_LE(t.observed(), 0.2 * t.predicted());
}

TEST(FixingMonteCarlo, UnderestimatedCovarianceFailsMoreThanPredicted) {
  // The draws of the first case, with twice the variance the resolver is told.
  const FailureTally t = runMonteCarlo({1, 0.0, 2.0, 1000, 5, 2201});
  t.print("L1, no ratio test, floats drawn with 2x the variance given");
  ASSERT_GE(t.decisions(), 200);
  // Measured 1079 against 369.5 (2.9; 7.1, 4.5 and 2.5 by bin): more than the prediction in
  // every bin, where calibrated the resolver stayed below it.
  for (std::size_t b = 0; b + 1 < FailureTally::kEdges.size(); ++b)
    EXPECT_GE(t.observed(b), 2.0 * t.predicted(b)) << "bin " << b;
  EXPECT_GE(t.observed(), 2.0 * t.predicted());
}

}  // namespace
}  // namespace slipguard::gnss
