#pragma once
// Double-differenced carrier phase between a rover and a base receiver.
//
// Measurement model: the carrier phase of satellite i, in metres (lambda_i times cycles), is the
// range plus lambda_i times an unknown integer-plus-receiver/satellite-offset ambiguity. Between
// the two receivers the satellite's phase offset cancels, which leaves a single-differenced
// (rover - base) ambiguity N_i in cycles per satellite, signal and continuous arc. Between
// satellite i and the reference r the receivers' clocks and phase offsets cancel:
//
//   z = (rho(s_i, p) - rho(s_r, p)) - (rho(s_i, b) - rho(s_r, b)) + dm + lambda_i N_i - lambda_r N_r + noise,
//
// rho the Sagnac-corrected range of satellite_range.h, p the rover antenna (ECEF), b the base,
// dm the DD of the model delays (troposphere; the ionosphere with the opposite sign to the code). The
// caller supplies baseTerm = (rho(s_i, b) - rho(s_r, b)) - dm. CDMA signals share one wavelength,
// lambda_i = lambda_r = lambda, and the ambiguity term is lambda (N_i - N_r) with N_i - N_r an
// integer; GLONASS FDMA gives each satellite its own (gnss/double_difference.h), and z is formed
// in metres with those wavelengths.
//
// Error:      e = [rho(s_i, p) - rho(s_r, p)] - baseTerm + lambda_i N_i - lambda_r N_r - z     (m)
//             (computed as lambda_r (N_i - N_r) + (lambda_i - lambda_r) N_i: exactly the
//             one-wavelength expression where they are equal)
// Whitening:  residual = e / sigma, sigma the standard deviation of this DD (m).
//
// Why single-differenced ambiguities: the factor subtracts the reference satellite's own
// parameter, so when the reference satellite changes, the same N_i stay valid and nothing is
// re-parameterised (DD ambiguities would have to be re-mapped at every change of reference).
// The price: a common shift of all N of one system and signal, N_i -> N_i + k, leaves every DD
// unchanged, so that direction is unobservable. With FDMA wavelengths the unobservable direction
// is the common shift in metres, N_i -> N_i + c / lambda_i (a shift of k cycles would move each DD
// by (lambda_i - lambda_r) k); it is removed the same way. The graph removes it (holds one arc, or adds a
// weak PriorFactor) so that the normal equations stay positive definite, and hands LAMBDA the
// double differences N_i - N_r, which are observable and integer.
//
// Parameter blocks: p[3] the rover antenna position (ECEF, m); N_sat[1] the single-differenced
// ambiguity of satellite i's arc (cycles of lambda_i); N_ref[1] that of the reference satellite's
// arc (cycles of lambda_r).
#include "factors/satellite_range.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

namespace slipguard::factors {

class DoubleDifferencedCarrierFactor {
 public:
  /// observedMetres: the DD carrier phase times lambda (m); baseTerm: see above (m);
  /// wavelength > 0 (m); sigma > 0 (m). Throws slipguard::Error on bad input.
  DoubleDifferencedCarrierFactor(const DdSatellites& sats, double observedMetres, double baseTerm,
                                 double wavelength, double sigma);
  /// FDMA: the satellite's and the reference's own wavelengths (> 0, m); observedMetres the DD
  /// of the single differences in metres.
  DoubleDifferencedCarrierFactor(const DdSatellites& sats, double observedMetres, double baseTerm,
                                 double satWavelength, double refWavelength, double sigma);

  template <typename T>
  bool operator()(const T* p, const T* N_sat, const T* N_ref, T* residual) const {
    const T geometry = (sagnacRange(sats_.sat, p) - sagnacRange(sats_.ref, p)) - baseTerm_;
    const T predicted = geometry + refWavelength_ * (N_sat[0] - N_ref[0]) + (satWavelength_ - refWavelength_) * N_sat[0];
    residual[0] = (predicted - observed_) / sigma_;
    return true;
  }

  /// The residual above at the antenna p (ECEF) with its gradient d r / d p; d r / d N_sat =
  /// satAmbiguityGradient(), d r / d N_ref = refAmbiguityGradient(). For the analytic cost
  /// functions (this one's Create and the lever-arm adapter's).
  double evaluate(const double* p, double N_sat, double N_ref, Eigen::Vector3d& dp) const;
  double satAmbiguityGradient() const { return satWavelength_ / sigma_; }
  double refAmbiguityGradient() const { return -refWavelength_ / sigma_; }

  /// The analytic cost function (blocks p[3], N_sat[1], N_ref[1]); the template above is its
  /// automatic-differentiation reference in the tests.
  static ceres::CostFunction* Create(const DdSatellites& sats, double observedMetres, double baseTerm,
                                     double wavelength, double sigma);
  static ceres::CostFunction* Create(const DdSatellites& sats, double observedMetres, double baseTerm,
                                     double satWavelength, double refWavelength, double sigma);

 private:
  DdSatellites sats_;
  double observed_;
  double baseTerm_;
  double satWavelength_, refWavelength_;
  double sigma_;
};

}  // namespace slipguard::factors
