#pragma once
// Gaussian prior on an attitude (body->ECEF quaternion), in the tangent space of the mean:
//
// Error:      e = Log(q_mean^-1 q)            (3, rad, body axes of the mean)
// Whitening:  residual_k = e_k / sigma_k
//
// Used on the first state of an IMU session with the coarse alignment as the mean and wide
// sigmas, so that a heading that the data never observes (a rover that never accelerates
// horizontally) stays defined instead of making the normal equations singular.
//
// Parameter block: q[4], Eigen order (x, y, z, w), ceres::EigenQuaternionManifold.
#include "factors/rotation_math.h"

#include <Eigen/Geometry>

#include <ceres/autodiff_cost_function.h>

namespace slipguard::factors {

class AttitudePriorFactor {
 public:
  /// sigma (rad) per body axis, each finite and > 0; mean a unit quaternion. Throws
  /// slipguard::Error otherwise.
  AttitudePriorFactor(const Eigen::Quaterniond& mean, const Eigen::Vector3d& sigma);

  template <typename T>
  bool operator()(const T* q, T* residual) const {
    const Eigen::Quaternion<T> x(q[3], q[0], q[1], q[2]);
    const Eigen::Matrix<T, 3, 1> e = autodiffQuaternionLog<T>(meanInverse_.cast<T>() * x);
    for (int k = 0; k < 3; ++k) residual[k] = e[k] / sigma_[k];
    return true;
  }

  static ceres::CostFunction* Create(const Eigen::Quaterniond& mean, const Eigen::Vector3d& sigma);

 private:
  Eigen::Quaterniond meanInverse_;
  Eigen::Vector3d sigma_;
};

}  // namespace slipguard::factors
