#pragma once
// Random walk of the attitude between two states that no IMU measurement connects (a gap in the
// IMU log): what the vehicle turned by in between is unknown, so it is modelled as a rotation of
// zero mean with a variance growing with the time between them:
//
//   Log(q_i^-1 q_j) ~ N(0, Q dt I),     Q the attitude's spectral density (rad^2/s)
//
// Error:      e = Log(q_i^-1 q_j)         (3, rad, body axes of state i)
// Whitening:  residual = e / sqrt(Q dt)
//
// It keeps the attitude after the gap tied to the one before, loosely, so that the normal
// equations stay positive definite until the IMU factors after the gap observe it again.
//
// Parameter blocks: q_i[4], q_j[4], Eigen order (x, y, z, w), ceres::EigenQuaternionManifold.
#include "factors/rotation_math.h"

#include <Eigen/Geometry>

#include <ceres/autodiff_cost_function.h>

namespace slipguard::factors {

class AttitudeRandomWalkFactor {
 public:
  /// dt > 0 (s), density > 0 (rad^2/s), both finite. Throws slipguard::Error otherwise.
  AttitudeRandomWalkFactor(double dt, double density);

  template <typename T>
  bool operator()(const T* qi, const T* qj, T* residual) const {
    const Eigen::Quaternion<T> a(qi[3], qi[0], qi[1], qi[2]), b(qj[3], qj[0], qj[1], qj[2]);
    const Eigen::Matrix<T, 3, 1> e = autodiffQuaternionLog<T>(a.conjugate() * b);
    for (int k = 0; k < 3; ++k) residual[k] = e[k] * weight_;
    return true;
  }

  static ceres::CostFunction* Create(double dt, double density);

  /// 1 / sqrt(Q dt) (1/rad).
  double weight() const { return weight_; }

 private:
  double weight_;
};

}  // namespace slipguard::factors
