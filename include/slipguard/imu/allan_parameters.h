#pragma once
// Noise parameters read off an Allan deviation curve (IEEE Std 952-1997 Annex C).
// The usable curve (points with at least 8 independent clusters) is fitted, by weighted least
// squares on the Allan variance with weights edf / (2 sigma^4) (the variance of the estimate),
// with the three straight lines of the log-log plot at once:
//   sigma^2(tau) = N^2 / tau + F^2 + K^2 tau / 3          (all coefficients >= 0)
// so each line is read where the others do not bias it:
//   white (ARW/VRW)   the slope -1/2 line, read at tau = 1 s: N
//   rate random walk  the slope +1/2 line, read at tau = 3 s: K; reported only where it is
//                     observable (K^2 > 3 of its standard deviations and the K term is at least
//                     a quarter of the curve at the last usable tau)
//   bias instability  B = sigma_min / 0.664 (0.664 = sqrt(2 ln 2 / pi)), with its tau: the flat
//                     minimum of the fitted curve over the usable taus (the raw curve's own
//                     minimum is biased low by the noise of its many long-tau points; with a
//                     white-only record the minimum is the last usable tau and minimumReached
//                     is false: B is then an upper bound).
// When RRW is not observable, randomWalkOrBound() gives the largest K compatible with the curve:
//   K <= sigma_min sqrt(3 / tau_min).
// A signal linearly interpolated off its sampling instants (mean b = u (1 - u), see
// interpolation_noise.h) has the white line lowered to N^2 / tau (1 - 3b / m) at m samples: with
// `interpolationMix` = b the white term is fitted with that shape, so N is the density of the
// noise, not of the interpolator (b = 0: the plain fit).
#include "slipguard/imu/allan_deviation.h"

#include <optional>
#include <vector>

namespace slipguard::imu {

struct AllanParameters {
  double white = 0.0;              // unit/sqrt(s)   (rad/sqrt(s), m/s/sqrt(s))
  bool whiteFitted = false;        // false: no white term in the fit; value read at the tau nearest 1 s
  double biasInstability = 0.0;    // unit
  double biasInstabilityTauS = 0.0;
  bool minimumReached = false;     // false: the curve still falls at its last usable tau
  std::optional<double> rateRandomWalk;  // unit/sqrt(s) per s: K

  /// K from the fit, or the bound sigma_min sqrt(3 / tau_min) when not observable.
  double randomWalkOrBound() const;
};

/// Local log-log slope at each point (least-squares over +-2 neighbours).
std::vector<double> allanLocalSlopes(const std::vector<AllanPoint>& curve);

/// The fitted coefficients of sigma^2 = white^2 / tau + flat^2 + rrw^2 tau / 3 and the standard
/// deviation of each squared coefficient (from the weighted normal equations).
struct AllanModelFit {
  double whiteSq = 0, flatSq = 0, rrwSq = 0;
  double whiteSqStd = 0, flatSqStd = 0, rrwSqStd = 0;
  double interpolationMix = 0;  // b: the white term of the measured curve is whiteSq / tau (1 - 3b / m)
  /// The noise's own curve (the interpolator's loss taken out).
  double variance(double tau) const { return whiteSq / tau + flatSq + rrwSq * tau / 3.0; }
  /// The curve as measured at cluster size m.
  double measuredVariance(double tau, long m) const;
};
AllanModelFit fitAllanModel(const std::vector<AllanPoint>& curve, std::size_t usable, double interpolationMix = 0.0);

AllanParameters extractAllanParameters(const std::vector<AllanPoint>& curve, long sampleCount, double interpolationMix = 0.0);

}  // namespace slipguard::imu
