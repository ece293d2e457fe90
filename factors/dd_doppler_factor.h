#pragma once
// Double-differenced Doppler (range rate) between a moving rover and a static base.
//
// Measurement model: a Doppler shift D (Hz) of a carrier of wavelength lambda is a range rate
// -lambda D (m/s, positive when the range grows). Differenced between receivers and satellites
// the receiver clock drifts and satellite clock drifts cancel:
//
//   z = rho'(s_i, s_i', p, v) - rho'(s_r, s_r', p, v) - (rho'_b,i - rho'_b,r) + noise,
//
// rho' the Sagnac-corrected range rate of satellite_range.h, s and s' the satellites' ECEF
// positions and velocities at the rover's transmit times, p and v the rover antenna's position
// and velocity (ECEF). The base is static; its range-rate difference comes in from the caller
// as baseTerm = rho'_b,i - rho'_b,r.
//
// Error:      e = [rho'(s_i, s_i', p, v) - rho'(s_r, s_r', p, v)] - baseTerm - z     (m/s)
// Whitening:  residual = e / sigma, sigma the standard deviation of this DD (m/s).
//
// Parameter blocks: p[3] the rover antenna position (ECEF, m), v[3] its velocity (ECEF, m/s).
// The position enters only through the line of sight, weakly (about |s' - v| / |s - p|, 2e-4
// per metre), but it is a parameter so that the factor is exact at any linearisation point.
#include "factors/satellite_range.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

namespace slipguard::factors {

class DoubleDifferencedDopplerFactor {
 public:
  /// observedRangeRate: the DD range rate -lambda * DD Doppler (m/s); baseTerm: see above (m/s);
  /// sigma > 0 (m/s). Throws slipguard::Error on bad input.
  DoubleDifferencedDopplerFactor(const DdSatellites& sats, double observedRangeRate, double baseTerm, double sigma);

  template <typename T>
  bool operator()(const T* p, const T* v, T* residual) const {
    const T predicted = (sagnacRangeRate(sats_.sat, sats_.satVelocity, p, v) -
                         sagnacRangeRate(sats_.ref, sats_.refVelocity, p, v)) -
                        baseTerm_;
    residual[0] = (predicted - observed_) / sigma_;
    return true;
  }

  /// The residual above at the antenna p, v (ECEF) with its gradients d r / d p and d r / d v
  /// (for the analytic cost functions: this one's Create and the lever-arm adapter's).
  double evaluate(const double* p, const double* v, Eigen::Vector3d& dp, Eigen::Vector3d& dv) const;

  /// The analytic cost function (blocks p[3], v[3]); the template above is its automatic-
  /// differentiation reference in the tests.
  static ceres::CostFunction* Create(const DdSatellites& sats, double observedRangeRate, double baseTerm,
                                     double sigma);

 private:
  DdSatellites sats_;
  double observed_;
  double baseTerm_;
  double sigma_;
};

}  // namespace slipguard::factors
