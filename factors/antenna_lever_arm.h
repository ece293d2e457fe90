#pragma once
// The GNSS factors with the antenna lever arm, for states at the IMU (DESIGN.md: the fused IMU
// sits at the array centroid; the antenna phase centre is at `lever` in the body frame from it):
//
//   p_ant = p + C_eb l
//   v_ant = v + C_eb (w_ib_b x l) - w_ie x (C_eb l)      (d/dt C_eb = C_eb [w_ib_b]x - [w_ie]x C_eb)
//
// w_ib_b is the measured (bias-corrected) body rate at the epoch, a constant here: its error
// (the gyro bias, ~1e-4 rad/s after calibration) moves v_ant by 1e-5 m/s for a 0.1 m arm.
// Each adapter wraps the GNSS-only factor of the same observable and adds the attitude block
// q[4] (Eigen order x, y, z, w) after the blocks of the IMU state it needs. Create() gives the
// analytic cost function (the chain rule through the GNSS factor's gradient at the antenna and
// rotatedVectorJacobian); the templates are the automatic-differentiation reference of the tests.
#include "factors/dd_carrier_factor.h"
#include "factors/dd_doppler_factor.h"
#include "factors/dd_pseudorange_factor.h"
#include "slipguard/core/constants.h"

#include <Eigen/Geometry>

namespace slipguard::factors {

/// d (C(q) l) / d q for the ambient quaternion q = (x, y, z, w), Eigen's rotation formula
/// C l = l + 2 w (u x l) + u x (2 u x l), u = (x, y, z), differentiated as written (so it equals
/// automatic differentiation through Eigen, off the unit sphere too):
///   d/dw = 2 (u x l),   d/du = -2 w [l]x - 2 [u x l]x - 2 [u]x [l]x.
Eigen::Matrix<double, 3, 4> rotatedVectorJacobian(const double* q, const Eigen::Vector3d& l);

/// d p_ant / d (p, delta) at q, delta the tangent of ceres::EigenQuaternionManifold (Plus(q, delta)
/// turns q by 2 |delta|, so a rotation vector dtheta is 2 delta): [I | (d C l / d q) (d Plus / d delta)].
/// The antenna's covariance from the IMU state's joint (p, attitude tangent) covariance S is J S J^T.
Eigen::Matrix<double, 3, 6> antennaPositionTangentJacobian(const double* q, const Eigen::Vector3d& lever);

template <typename T>
void antennaPosition(const T* p, const T* q, const Eigen::Vector3d& lever, T* out) {
  const Eigen::Quaternion<T> C(q[3], q[0], q[1], q[2]);
  const Eigen::Matrix<T, 3, 1> arm = C * lever.cast<T>();
  for (int k = 0; k < 3; ++k) out[k] = p[k] + arm[k];
}

template <typename T>
void antennaVelocity(const T* v, const T* q, const Eigen::Vector3d& lever, const Eigen::Vector3d& bodyRate, T* out) {
  const Eigen::Quaternion<T> C(q[3], q[0], q[1], q[2]);
  const Eigen::Matrix<T, 3, 1> w_ie(T(0), T(0), T(constants::kEarthRotationRate));
  const Eigen::Matrix<T, 3, 1> arm = C * lever.cast<T>();
  const Eigen::Matrix<T, 3, 1> rate = C * bodyRate.cross(lever).cast<T>() - w_ie.cross(arm);
  for (int k = 0; k < 3; ++k) out[k] = v[k] + rate[k];
}

/// DD pseudorange on the IMU state: blocks p[3], q[4].
class LeverArmPseudorangeFactor {
 public:
  LeverArmPseudorangeFactor(const DoubleDifferencedPseudorangeFactor& inner, const Eigen::Vector3d& lever)
      : inner_(inner), lever_(lever) {}
  template <typename T>
  bool operator()(const T* p, const T* q, T* residual) const {
    T antenna[3];
    antennaPosition(p, q, lever_, antenna);
    return inner_(antenna, residual);
  }
  /// The residual with its gradients (the analytic cost function's Jacobians).
  double evaluate(const double* p, const double* q, Eigen::Vector3d& dp, Eigen::Vector4d& dq) const;
  static ceres::CostFunction* Create(const DoubleDifferencedPseudorangeFactor& inner, const Eigen::Vector3d& lever);

 private:
  DoubleDifferencedPseudorangeFactor inner_;
  Eigen::Vector3d lever_;
};

/// DD carrier on the IMU state: blocks p[3], q[4], N_sat[1], N_ref[1].
class LeverArmCarrierFactor {
 public:
  LeverArmCarrierFactor(const DoubleDifferencedCarrierFactor& inner, const Eigen::Vector3d& lever)
      : inner_(inner), lever_(lever) {}
  template <typename T>
  bool operator()(const T* p, const T* q, const T* N_sat, const T* N_ref, T* residual) const {
    T antenna[3];
    antennaPosition(p, q, lever_, antenna);
    return inner_(antenna, N_sat, N_ref, residual);
  }
  /// The residual with its gradients; d r / d N_sat = satAmbiguityGradient(), d r / d N_ref =
  /// refAmbiguityGradient() (the inner factor's).
  double evaluate(const double* p, const double* q, double N_sat, double N_ref, Eigen::Vector3d& dp,
                  Eigen::Vector4d& dq) const;
  double satAmbiguityGradient() const { return inner_.satAmbiguityGradient(); }
  double refAmbiguityGradient() const { return inner_.refAmbiguityGradient(); }
  static ceres::CostFunction* Create(const DoubleDifferencedCarrierFactor& inner, const Eigen::Vector3d& lever);

 private:
  DoubleDifferencedCarrierFactor inner_;
  Eigen::Vector3d lever_;
};

/// DD Doppler on the IMU state: blocks p[3], v[3], q[4]; bodyRate = w_ib_b at the epoch (rad/s).
class LeverArmDopplerFactor {
 public:
  LeverArmDopplerFactor(const DoubleDifferencedDopplerFactor& inner, const Eigen::Vector3d& lever,
                        const Eigen::Vector3d& bodyRate)
      : inner_(inner), lever_(lever), bodyRate_(bodyRate) {}
  template <typename T>
  bool operator()(const T* p, const T* v, const T* q, T* residual) const {
    T antenna[3], antennaRate[3];
    antennaPosition(p, q, lever_, antenna);
    antennaVelocity(v, q, lever_, bodyRate_, antennaRate);
    return inner_(antenna, antennaRate, residual);
  }
  /// The residual with its gradients (the analytic cost function's Jacobians).
  double evaluate(const double* p, const double* v, const double* q, Eigen::Vector3d& dp, Eigen::Vector3d& dv,
                  Eigen::Vector4d& dq) const;
  static ceres::CostFunction* Create(const DoubleDifferencedDopplerFactor& inner, const Eigen::Vector3d& lever,
                                     const Eigen::Vector3d& bodyRate);

 private:
  DoubleDifferencedDopplerFactor inner_;
  Eigen::Vector3d lever_, bodyRate_;
};

}  // namespace slipguard::factors
