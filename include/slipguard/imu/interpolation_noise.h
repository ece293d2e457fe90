#pragma once
// What linear interpolation onto the cluster epochs does to white noise (epoch_series.h), so
// that the noise estimators read the IMU's own noise and not the resampler's.
//
// An IMU with white noise y_j (variance s^2 per sample, density N^2 = s^2 dt) interpolated at
// fraction u between y_j and y_{j+1}, z_k = (1 - u) y_j + u y_{j+1}, with b = u (1 - u) and the
// IMU sampling at the cluster rate (consecutive epochs bracket consecutive sample pairs):
//   var(z_k) = (1 - 2b) s^2,  cov(z_k, z_{k+1}) = b s^2,  all other lags 0
// so the density (the sum of the autocovariances) is s^2 dt = N^2, unchanged: a sum of M epochs
// (what preintegration forms) has variance (M - 2b) s^2. But estimators that look at single
// samples read low:
//   first differences  var(z_k - z_{k-1}) / 2 = (1 - 3b) s^2
//   overlapping Allan  sigma^2(tau = m dt) = N^2 / tau (1 - 3b / m)
// (the second difference of the interpolated integral is (1 - u) D_j + u D_{j+1} of the raw
// ones, var(D) = 2m s^2 dt^2, cov(D_j, D_{j+1}) = (2m - 3) s^2 dt^2). At 100 Hz a 1 ms offset is
// u = 0.1 or 0.9, b = 0.09: a single sample's sigma reads 9 % low, first differences 0.73 of the
// variance, and the white noise fitted over the whole curve 6 % low (measured on white noise,
// tests/imu/test_resample_noise.cpp); a 5 ms offset (b = 0.25): 29 %, 0.25 and 21 %.
// A slowly drifting u is accounted for by its mean b over the epochs used. The estimators divide
// these factors out: on-grid samples (b = 0) are read exactly as before.
#include <cstdint>
#include <vector>

namespace slipguard::imu {

/// b = mean of u (1 - u) over the epochs k with use[k] (u = fraction[k]); 0 when none.
double interpolationMix(const std::vector<double>& fraction, const std::vector<std::uint8_t>& use);

/// The share of the per-sample white variance that first differences read: 1 - 3b.
inline double differenceVarianceFactor(double b) { return 1.0 - 3.0 * b; }

/// The share of N^2 / tau that the overlapping Allan variance reads at cluster size m: 1 - 3b / m.
inline double allanWhiteFactor(double b, long m) { return 1.0 - 3.0 * b / static_cast<double>(m); }

}  // namespace slipguard::imu
