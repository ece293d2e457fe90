#pragma once
// Noise model of a (virtual) IMU, written by `slipguard fuse --noise NOISE.yaml` from the Allan
// analysis of the fused signal, and read by ins/ (error analysis) and the preintegration.
// All values SI, per board axis [x, y, z]:
//
//   # slipguard IMU noise model (SI, board frame, per axis x y z)
//   imus_fused: [0, 1, 2, 3]            # ids combined into this virtual IMU
//   rate_hz: 100
//   position_m: [0.0, 0.0, 0.0]          # where the virtual IMU is: the weighted array centroid
//   gyro_white_noise_rad_per_sqrt_s:   [..3]  # ARW N: sigma_Allan(1 s); continuous-time PSD
//                                              # sqrt = rad/s/sqrt(Hz); per-sample sigma = N/sqrt(dt)
//   accel_white_noise_mps_per_sqrt_s:  [..3]  # VRW, m/s^2/sqrt(Hz)
//   gyro_bias_instability_rps:         [..3]  # flat Allan minimum / 0.664
//   gyro_bias_instability_tau_s:       [..3]  # tau of that minimum
//   accel_bias_instability_mps2:       [..3]
//   accel_bias_instability_tau_s:      [..3]
//   gyro_bias_random_walk_rps_per_sqrt_s:    [..3]  # RRW K: sigma_Allan = K sqrt(tau/3)
//   accel_bias_random_walk_mps2_per_sqrt_s:  [..3]
//   bias_random_walk_source: allan      # or: bias_instability (RRW not observable in the
//                                       #     record; K = the bound 0.664 BI sqrt(3/tau_BI), see
//                                       #     allan_parameters.h)
//   analysis_window_s: [t0, t1]         # the static stretch analysed (s since log start)
//
// The white noise is the density of the fused signal (interpolation_noise.h): its samples,
// interpolated onto the cluster epochs, may each scatter up to sqrt(1 - 2u(1-u)) below
// N/sqrt(dt), with neighbours correlated, but a sum over many epochs, as the preintegration
// forms, has the variance of white samples of N/sqrt(dt): that is the figure to propagate.
//
// Reading accepts any subset of the optional keys being absent only for *_tau_s,
// bias_random_walk_source and analysis_window_s.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace slipguard::imu {

struct ImuNoiseModel {
  std::vector<int> imusFused;
  double rateHz = 100.0;
  Eigen::Vector3d positionM = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyroWhite = Eigen::Vector3d::Zero();        // rad/sqrt(s)
  Eigen::Vector3d accelWhite = Eigen::Vector3d::Zero();       // m/s/sqrt(s)
  Eigen::Vector3d gyroBiasInstability = Eigen::Vector3d::Zero();   // rad/s
  Eigen::Vector3d gyroBiasInstabilityTau = Eigen::Vector3d::Zero();
  Eigen::Vector3d accelBiasInstability = Eigen::Vector3d::Zero();  // m/s^2
  Eigen::Vector3d accelBiasInstabilityTau = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyroBiasRandomWalk = Eigen::Vector3d::Zero();    // rad/s/sqrt(s)
  Eigen::Vector3d accelBiasRandomWalk = Eigen::Vector3d::Zero();   // m/s^2/sqrt(s)
  std::string biasRandomWalkSource = "allan";
  double windowStartS = 0.0, windowEndS = 0.0;
};

ImuNoiseModel readImuNoiseModel(const std::string& path);
void writeImuNoiseModel(const std::string& path, const ImuNoiseModel& model);

}  // namespace slipguard::imu
