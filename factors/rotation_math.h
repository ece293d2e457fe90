#pragma once
// Quaternion exponential and logarithm templated for Ceres' automatic differentiation, on
// Eigen quaternions, through ceres/rotation.h (which handles the zero angle with its Taylor
// series, where a naive sqrt would give a NaN derivative).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ceres/rotation.h>

namespace slipguard::factors {

/// exp: rotation vector (rad) -> unit quaternion.
template <typename T>
Eigen::Quaternion<T> autodiffQuaternionExp(const Eigen::Matrix<T, 3, 1>& phi) {
  const T aa[3] = {phi[0], phi[1], phi[2]};
  T q[4];  // w, x, y, z
  ceres::AngleAxisToQuaternion(aa, q);
  return Eigen::Quaternion<T>(q[0], q[1], q[2], q[3]);
}

/// log: unit quaternion -> rotation vector (rad), angle in [0, pi] (q and -q give the same).
template <typename T>
Eigen::Matrix<T, 3, 1> autodiffQuaternionLog(const Eigen::Quaternion<T>& q) {
  const T sign = q.w() < T(0) ? T(-1) : T(1);
  const T wxyz[4] = {sign * q.w(), sign * q.x(), sign * q.y(), sign * q.z()};
  T aa[3];
  ceres::QuaternionToAngleAxis(wxyz, aa);
  return Eigen::Matrix<T, 3, 1>(aa[0], aa[1], aa[2]);
}

}  // namespace slipguard::factors
