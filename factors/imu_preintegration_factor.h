#pragma once
// Preintegrated IMU factor between the states of two consecutive GNSS epochs i and j
// (ins/preintegration.h has the model and its derivation).
//
// Error (9: rad, m/s, m), with dR, dV, dP corrected to first order for the bias b_i:
//   e_R = Log( dR(b)^T C_i^T exp([w_ie]x T) C_j )
//   e_v = C_i^T (v_j - v_i - g T + 2 w_ie x (v_i T + g T^2/2)) + w_b x (W + 2 dP) - dV(b)
//   e_p = C_i^T (p_j - p_i - v_i T - g T^2/2 + 2 w_ie x (v_i T^2/2 + g T^3/6)) + w_b x (Wi + 2 Pi) - dP(b)
//   w_b = C_i^T w_ie
// Whitening: residual = S e, S^T S = the inverse of the preintegration covariance.
// g is normal gravity at the midpoint of the two states' positions when the factor is made
// (3e-6 m/s^2 per metre of error: a position known to metres is plenty).
//
// Parameter blocks: p_i[3], q_i[4], v_i[3], b_i[6], p_j[3], q_j[4], v_j[3]: positions and
// velocities of the IMU (ECEF, m and m/s), attitudes body->ECEF as Eigen quaternions (x, y, z, w
// in memory, ceres::EigenQuaternionManifold), bias [gyro rad/s, accel m/s^2]. The bias of j is
// tied to b_i by the BiasRandomWalkFactor.
#include "factors/rotation_math.h"
#include "slipguard/ins/preintegration.h"

#include <ceres/autodiff_cost_function.h>

#include <memory>

namespace slipguard::factors {

class ImuPreintegrationFactor {
 public:
  /// Throws slipguard::Error for a zero-length interval, a non-finite value or a covariance
  /// that is not positive definite.
  ImuPreintegrationFactor(std::shared_ptr<const ins::ImuPreintegration> preintegration, const Eigen::Vector3d& gravity);

  template <typename T>
  bool operator()(const T* p_i, const T* q_i, const T* v_i, const T* b_i, const T* p_j, const T* q_j, const T* v_j,
                  T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    using Mat3 = Eigen::Matrix<T, 3, 3>;
    const ins::ImuPreintegration& pre = *preintegration_;
    const double dt = pre.duration();
    const Vec3 pi(p_i[0], p_i[1], p_i[2]), vi(v_i[0], v_i[1], v_i[2]);
    const Vec3 pj(p_j[0], p_j[1], p_j[2]), vj(v_j[0], v_j[1], v_j[2]);
    const Eigen::Quaternion<T> qi(q_i[3], q_i[0], q_i[1], q_i[2]), qj(q_j[3], q_j[0], q_j[1], q_j[2]);
    const Vec3 dbg = Vec3(b_i[0], b_i[1], b_i[2]) - pre.bias().head<3>().cast<T>();
    const Vec3 dba = Vec3(b_i[3], b_i[4], b_i[5]) - pre.bias().tail<3>().cast<T>();

    const Eigen::Quaternion<T> dR = pre.deltaRotation().cast<T>() * autodiffQuaternionExp<T>(pre.dR_dbg().cast<T>() * dbg);
    const Vec3 dV = pre.deltaVelocity().cast<T>() + pre.dV_dbg().cast<T>() * dbg + pre.dV_dba().cast<T>() * dba;
    const Vec3 dP = pre.deltaPosition().cast<T>() + pre.dP_dbg().cast<T>() * dbg + pre.dP_dba().cast<T>() * dba;

    const Mat3 CiT = qi.toRotationMatrix().transpose();
    const Vec3 w_ie = earthRate_.cast<T>(), g = gravity_.cast<T>();
    const Vec3 w_b = CiT * w_ie;
    const Vec3 e_v = CiT * (vj - vi - g * dt + T(2.0) * w_ie.cross(vi * dt + g * (0.5 * dt * dt))) +
                     w_b.cross((pre.momentW() + 2.0 * pre.deltaPosition()).cast<T>()) - dV;
    const Vec3 e_p = CiT * (pj - pi - vi * dt - g * (0.5 * dt * dt) +
                            T(2.0) * w_ie.cross(vi * (0.5 * dt * dt) + g * (dt * dt * dt / 6.0))) +
                     w_b.cross((pre.momentWi() + 2.0 * pre.momentPi()).cast<T>()) - dP;
    const Eigen::Quaternion<T> earth = earthTurn_.cast<T>();
    const Vec3 e_R = autodiffQuaternionLog<T>(dR.conjugate() * qi.conjugate() * earth * qj);

    Eigen::Matrix<T, 9, 1> e;
    e << e_R, e_v, e_p;
    Eigen::Map<Eigen::Matrix<T, 9, 1>> r(residual);
    r = sqrtInformation_.cast<T>() * e;
    return true;
  }

  static ceres::CostFunction* Create(std::shared_ptr<const ins::ImuPreintegration> preintegration,
                                     const Eigen::Vector3d& gravity);

  const Eigen::Matrix<double, 9, 9>& sqrtInformation() const { return sqrtInformation_; }

 private:
  std::shared_ptr<const ins::ImuPreintegration> preintegration_;
  Eigen::Vector3d gravity_;
  Eigen::Vector3d earthRate_;
  Eigen::Quaterniond earthTurn_;  // exp(+[w_ie]x T)
  Eigen::Matrix<double, 9, 9> sqrtInformation_;
};

}  // namespace slipguard::factors
