#include "slipguard/imu/allan_parameters.h"

#include "slipguard/imu/interpolation_noise.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace slipguard::imu {
namespace {
constexpr double kFlickerFactor = 0.664;  // sqrt(2 ln 2 / pi), IEEE Std 952 C.1.4
constexpr long kMinClusters = 8;          // points with fewer independent clusters are too noisy

// Weighted least squares of v_i = sum_j c_j basis_j(tau_i) over the active basis terms only;
// false if their normal matrix is singular. Variances are scaled by `scale` (~ their typical
// size) so the normal matrix is well conditioned.
bool solveActive(const std::vector<AllanPoint>& curve, std::size_t usable, const std::vector<double>& weights,
                 const int active[3], double scale, double mix, Eigen::Vector3d& coef, Eigen::Vector3d& stdev) {
  std::vector<int> idx;
  for (int j = 0; j < 3; ++j)
    if (active[j]) idx.push_back(j);
  const int k = static_cast<int>(idx.size());
  Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd atb = Eigen::VectorXd::Zero(k);
  for (std::size_t i = 0; i < usable; ++i) {
    const double t = curve[i].tauS;
    const double basis[3] = {allanWhiteFactor(mix, curve[i].m) / t, 1.0, t / 3.0};
    Eigen::VectorXd row(k);
    for (int a = 0; a < k; ++a) row[a] = basis[idx[a]];
    const double w = weights[i] * scale * scale;
    ata += w * row * row.transpose();
    atb += w * row * (curve[i].adev * curve[i].adev / scale);
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(ata);
  if (!lu.isInvertible()) return false;
  const Eigen::VectorXd c = lu.solve(atb);
  const Eigen::MatrixXd cov = lu.inverse();
  coef.setZero();
  stdev.setZero();
  for (int a = 0; a < k; ++a) {
    coef[idx[a]] = c[a] * scale;
    stdev[idx[a]] = std::sqrt(std::max(cov(a, a), 0.0)) * scale;
  }
  return true;
}
}  // namespace

double AllanParameters::randomWalkOrBound() const {
  if (rateRandomWalk) return *rateRandomWalk;
  if (biasInstabilityTauS <= 0) return 0.0;
  return kFlickerFactor * biasInstability * std::sqrt(3.0 / biasInstabilityTauS);
}

std::vector<double> allanLocalSlopes(const std::vector<AllanPoint>& curve) {
  std::vector<double> slopes(curve.size(), 0.0);
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const std::size_t a = i >= 2 ? i - 2 : 0, b = std::min(i + 2, curve.size() - 1);
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (std::size_t j = a; j <= b; ++j) {
      if (curve[j].adev <= 0) continue;
      const double x = std::log10(curve[j].tauS), y = std::log10(curve[j].adev);
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
    }
    const double den = n * sxx - sx * sx;
    slopes[i] = (n >= 2 && den > 0) ? (n * sxy - sx * sy) / den : 0.0;
  }
  return slopes;
}

double AllanModelFit::measuredVariance(double tau, long m) const {
  return whiteSq / tau * allanWhiteFactor(interpolationMix, m) + flatSq + rrwSq * tau / 3.0;
}

AllanModelFit fitAllanModel(const std::vector<AllanPoint>& curve, std::size_t usable, double interpolationMix) {
  AllanModelFit fit;
  fit.interpolationMix = interpolationMix;
  usable = std::min(usable, curve.size());
  if (usable == 0) return fit;
  // Weights: var(sigma^2 estimate) ~ 2 sigma^4 / edf; sigma from the data first, then from the
  // model (the data's own noise would otherwise pull the fit down).
  std::vector<double> weights(usable);
  for (std::size_t i = 0; i < usable; ++i) {
    const double v = std::max(curve[i].adev * curve[i].adev, 1e-300);
    weights[i] = std::max(curve[i].edf, 1.0) / (2.0 * v * v);
  }
  double scale = 0;
  for (std::size_t i = 0; i < usable; ++i) scale = std::max(scale, curve[i].adev * curve[i].adev);
  if (scale <= 0) return fit;
  for (int iteration = 0; iteration < 4; ++iteration) {
    // Non-negative least squares by trying every subset of terms and keeping the best feasible one.
    double bestCost = INFINITY;
    Eigen::Vector3d best = Eigen::Vector3d::Zero(), bestStd = Eigen::Vector3d::Zero();
    for (int mask = 1; mask < 8; ++mask) {
      const int active[3] = {mask & 1, (mask >> 1) & 1, (mask >> 2) & 1};
      Eigen::Vector3d c, s;
      if (!solveActive(curve, usable, weights, active, scale, interpolationMix, c, s) || c.minCoeff() < 0) continue;
      double cost = 0;
      for (std::size_t i = 0; i < usable; ++i) {
        const double t = curve[i].tauS;
        const double white = c[0] / t * allanWhiteFactor(interpolationMix, curve[i].m);
        const double r = curve[i].adev * curve[i].adev - (white + c[1] + c[2] * t / 3.0);
        cost += weights[i] * r * r;
      }
      if (cost < bestCost) bestCost = cost, best = c, bestStd = s;
    }
    fit.whiteSq = best[0], fit.flatSq = best[1], fit.rrwSq = best[2];
    fit.whiteSqStd = bestStd[0], fit.flatSqStd = bestStd[1], fit.rrwSqStd = bestStd[2];
    for (std::size_t i = 0; i < usable; ++i) {
      const double v = std::max(fit.measuredVariance(curve[i].tauS, curve[i].m), 1e-300);
      weights[i] = std::max(curve[i].edf, 1.0) / (2.0 * v * v);
    }
  }
  return fit;
}

AllanParameters extractAllanParameters(const std::vector<AllanPoint>& curve, long sampleCount, double interpolationMix) {
  AllanParameters p;
  if (curve.empty()) return p;
  std::size_t usable = 0;
  while (usable < curve.size() && curve[usable].m * kMinClusters <= sampleCount) ++usable;
  usable = std::max<std::size_t>(usable, std::min<std::size_t>(3, curve.size()));

  // Bias instability: the minimum of the fitted curve over the usable taus (the measured curve's
  // own minimum is biased low by the estimation noise of its many long-tau points).
  const AllanModelFit fit = fitAllanModel(curve, usable, interpolationMix);
  std::size_t iMin = 0;
  for (std::size_t i = 1; i < usable; ++i)
    if (fit.variance(curve[i].tauS) < fit.variance(curve[iMin].tauS)) iMin = i;
  p.biasInstability = std::sqrt(fit.variance(curve[iMin].tauS)) / kFlickerFactor;
  p.biasInstabilityTauS = curve[iMin].tauS;
  p.minimumReached = iMin + 1 < usable;

  if (fit.whiteSq > 0) {
    p.white = std::sqrt(fit.whiteSq);  // the -1/2 line sqrt(whiteSq / tau) at tau = 1 s
    p.whiteFitted = true;
  } else {
    std::size_t iOne = 0;
    for (std::size_t i = 0; i < curve.size(); ++i)
      if (std::fabs(std::log(curve[i].tauS)) < std::fabs(std::log(curve[iOne].tauS))) iOne = i;
    p.white = curve[iOne].adev * std::sqrt(curve[iOne].tauS / allanWhiteFactor(interpolationMix, curve[iOne].m));
  }
  const double tauLast = curve[usable - 1].tauS;
  const bool significant = fit.rrwSq > 3.0 * fit.rrwSqStd;
  const bool visible = fit.rrwSq * tauLast / 3.0 >= 0.25 * fit.variance(tauLast);
  if (fit.rrwSq > 0 && significant && visible) p.rateRandomWalk = std::sqrt(fit.rrwSq);  // sqrt(K^2 * 3 / 3) at tau = 3 s
  return p;
}

}  // namespace slipguard::imu
