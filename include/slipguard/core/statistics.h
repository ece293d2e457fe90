#pragma once
// Quantiles of the standard normal and chi-square distributions, shared by the Allan
// confidence intervals (imu/), the slip-detection thresholds (ins/, gnss/) and the slip
// stage's model tests (graph/).
#include <vector>

namespace slipguard {

/// z with P(N(0,1) < z) = p, to double precision (Acklam's rational approximation refined by
/// one Halley step on the CDF 0.5 erfc(-z/sqrt 2)). Throws slipguard::Error unless 0 < p < 1.
double normalQuantile(double p);

/// z with P(|N(0,1)| > z) = alpha (two-sided), i.e. normalQuantile(1 - alpha/2).
double twoSidedNormalQuantile(double alpha);

/// The median of `values` (the mean of the two middle ones for an even count); 0 when empty.
double median(std::vector<double> values);

/// x with P(chi2(dof) > x) = alpha, by bisection on the regularised upper incomplete gamma
/// function Q(dof/2, x/2) (series / continued fraction). Throws slipguard::Error unless
/// dof >= 1 and 0 < alpha < 1.
double chiSquareUpperQuantile(int dof, double alpha);

}  // namespace slipguard
