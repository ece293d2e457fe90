#include "slipguard/core/statistics.h"

#include "slipguard/core/error.h"

#include <algorithm>
#include <cmath>

namespace slipguard {
namespace {
// Acklam's rational approximation (relative error < 1.2e-9), for p <= 0.5 by symmetry below.
double acklam(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  if (p < lo) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}
}  // namespace

double normalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw Error("normal quantile: probability must be in (0, 1), got " + std::to_string(p));
  // Work in the lower tail, where p itself (not 1 - p) carries the digits.
  const bool upper = p > 0.5;
  const double tail = upper ? 1.0 - p : p;
  double z = acklam(tail);
  // One Halley step: e = Phi(z) - tail, with Phi from erfc (accurate in the tail).
  const double e = 0.5 * std::erfc(-z / std::sqrt(2.0)) - tail;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(0.5 * z * z);
  z -= u / (1.0 + 0.5 * z * u);
  return upper ? -z : z;
}

double twoSidedNormalQuantile(double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0)) throw Error("two-sided normal quantile: alpha must be in (0, 1), got " + std::to_string(alpha));
  return -normalQuantile(0.5 * alpha);
}

namespace {
// Upper regularised incomplete gamma Q(a, x) = Gamma(a, x) / Gamma(a): the series of P for
// x < a + 1, Lentz's continued fraction for Q beyond (both converge fast there).
double upperGammaQ(double a, double x) {
  if (x <= 0) return 1.0;
  const double logPrefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000 && std::abs(term) > 1e-16 * std::abs(sum); ++n) sum += term *= x / (a + n);
    return 1.0 - sum * std::exp(logPrefix);
  }
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int n = 1; n < 1000; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    d = std::abs(d) < tiny ? tiny : d;
    c = b + an / c;
    c = std::abs(c) < tiny ? tiny : c;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(logPrefix) * h;
}
}  // namespace

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (values.size() % 2) return *mid;
  return 0.5 * (*mid + *std::max_element(values.begin(), mid));
}

double chiSquareUpperQuantile(int dof, double alpha) {
  if (dof < 1) throw Error("chi-square quantile: dof must be at least 1, got " + std::to_string(dof));
  if (!(alpha > 0.0 && alpha < 1.0)) throw Error("chi-square quantile: alpha must be in (0, 1), got " + std::to_string(alpha));
  // P(chi2_k > x) = Q(k/2, x/2), decreasing in x: bisection to double precision.
  double lo = 0.0, hi = dof + 10.0;
  while (upperGammaQ(0.5 * dof, 0.5 * hi) > alpha) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (upperGammaQ(0.5 * dof, 0.5 * mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace slipguard
