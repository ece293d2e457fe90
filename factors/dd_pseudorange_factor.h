#pragma once
// Double-differenced pseudorange between a rover and a base receiver.
//
// Measurement model: with rho(s, p) the Sagnac-corrected range of satellite_range.h, the rover
// antenna at p (ECEF) and the base b, the double difference of the code of the non-reference
// satellite i against the reference satellite r is
//
//   z = (rho(s_i, p) - rho(s_r, p)) - (rho(s_i, b) - rho(s_r, b)) + dm + noise,
//
// where the receiver clocks cancel between satellites and the satellite clocks between
// receivers. The base's part and any model difference dm (troposphere, ionosphere) are known
// to the caller and come in as one number, baseTerm = (rho(s_i, b) - rho(s_r, b)) - dm.
//
// Error:      e = [rho(s_i, p) - rho(s_r, p)] - baseTerm - z                (m)
// Whitening:  residual = e / sigma, sigma the standard deviation of this DD (m).
//
// (The DDs of one group are correlated through their common reference; this factor whitens
// each one by its own sigma only, so the caller chooses sigma with that in mind.)
//
// Parameter block: p[3], the rover antenna position (ECEF, m).
#include "factors/satellite_range.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

namespace slipguard::factors {

class DoubleDifferencedPseudorangeFactor {
 public:
  /// observedMetres: the DD pseudorange (m); baseTerm: see above (m); sigma > 0 (m).
  /// Throws slipguard::Error for a non-positive sigma, non-finite values or sat == ref.
  DoubleDifferencedPseudorangeFactor(const DdSatellites& sats, double observedMetres, double baseTerm,
                                     double sigma);

  template <typename T>
  bool operator()(const T* p, T* residual) const {
    const T predicted = (sagnacRange(sats_.sat, p) - sagnacRange(sats_.ref, p)) - baseTerm_;
    residual[0] = (predicted - observed_) / sigma_;
    return true;
  }

  /// The residual above at the antenna p (ECEF) with its gradient d r / d p (for the analytic
  /// cost functions: this one's Create and the lever-arm adapter's).
  double evaluate(const double* p, Eigen::Vector3d& dp) const;

  /// The analytic cost function (block p[3]); the template above is its automatic-differentiation
  /// reference in the tests.
  static ceres::CostFunction* Create(const DdSatellites& sats, double observedMetres, double baseTerm,
                                     double sigma);

 private:
  DdSatellites sats_;
  double observed_;
  double baseTerm_;
  double sigma_;
};

}  // namespace slipguard::factors
