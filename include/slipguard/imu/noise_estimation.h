#pragma once
// Each IMU's white-noise variance, per sensor and axis, from the IMUs themselves (no static
// period needed): with n >= 3 IMUs seeing the same motion, the residual of IMU i against the
// mean of the others, e_i = x_i - mean_{j != i} x_j, has
//   var(e_i) = s_i^2 + (1 / (n-1)^2) sum_{j != i} s_j^2 ,
// a linear system in the s^2 that is solved directly. var(e_i) is taken robustly from first
// differences, var = (1.4826 MAD(delta e))^2 / 2, which is blind to bias steps, stuck stretches
// and slow motion differences. n = 2 splits var(x1 - x2) equally; n = 1 uses the IMU's own
// differences (an upper bound that includes motion).
// Off-grid IMUs: first differences of an IMU interpolated with mean b = u (1 - u) read
// c = 1 - 3b of its variance (interpolation_noise.h), so each s_j^2 above enters as c_j s_j^2
// and the system is solved with those factors: the result is the raw samples' variance (the
// density times the rate), whatever the IMU's timing offset.
#include "slipguard/imu/epoch_series.h"

#include <Eigen/Core>

#include <map>
#include <vector>

namespace slipguard::imu {

struct ImuNoiseEstimate {
  Eigen::Vector3d gyroVariance = Eigen::Vector3d::Ones();   // per raw sample, (rad/s)^2 (= N^2 rate)
  Eigen::Vector3d accelVariance = Eigen::Vector3d::Ones();  // per raw sample, (m/s^2)^2
};

/// Robust variance of white noise from its first differences: (1.4826 MAD)^2 / 2.
double robustDifferenceVariance(const std::vector<double>& values);

std::map<int, ImuNoiseEstimate> estimateImuNoise(const std::map<int, EpochSeries>& series);

}  // namespace slipguard::imu
