#pragma once
// Random walk of the IMU biases between two consecutive states.
//
// Model: each bias component is a random walk with density K (gyro rad/s/sqrt(s), accel
// m/s^2/sqrt(s): the noise model's bias random walk), so over dt
//   b_j - b_i ~ N(0, diag(K^2) dt).
// Error:      e = b_j - b_i                      (6: rad/s, m/s^2)
// Whitening:  residual_k = e_k / (K_k sqrt(dt))
//
// Parameter blocks: b_i[6], b_j[6] = [gyro bias (rad/s), accel bias (m/s^2)], body frame.
#include <Eigen/Core>

#include <ceres/sized_cost_function.h>

namespace slipguard::factors {

class BiasRandomWalkFactor : public ceres::SizedCostFunction<6, 6, 6> {
 public:
  /// dt > 0 (s); every density finite and > 0. Throws slipguard::Error otherwise.
  BiasRandomWalkFactor(double dt, const Eigen::Vector3d& gyroRandomWalk, const Eigen::Vector3d& accelRandomWalk);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  /// 1 / sigma per component.
  const Eigen::Matrix<double, 6, 1>& weights() const { return weights_; }

 private:
  Eigen::Matrix<double, 6, 1> weights_;
};

}  // namespace slipguard::factors
