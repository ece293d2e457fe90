#pragma once
// IMU preintegration between two GNSS epochs (Forster, Carlone, Dellaert, Scaramuzza, "On-Manifold
// Preintegration for Real-Time Visual-Inertial Odometry", IEEE T-RO 2017), in ECEF with the
// Earth's rotation and normal gravity (DESIGN.md: the Earth rate is 7x the cluster's gyro bias
// instability, so these terms are not optional).
//
// With tau the time since t_i, u(tau) = dR(tau) (f - b_a) the bias-corrected specific force in
// the body frame of t_i, and Omega = [w_ie]x, the ECEF mechanisation of ins/strapdown.h
//   dC/dt = C [w - b_g]x - Omega C,   dv/dt = C f + g - 2 Omega v,   dp/dt = v
// integrates exactly in the attitude, C(tau) = exp(-Omega tau) C_i dR(tau), and to first order
// in w_ie (the next term is w_ie^2 g T^4 / 24 = 1e-5 m over 9 s) in velocity and position:
//   v_j = v_i + g T - 2 Omega (v_i T + g T^2/2) + C_i (dV - [w_b]x (W + 2 dP))
//   p_j = p_i + v_i T + g T^2/2 - 2 Omega (v_i T^2/2 + g T^3/6) + C_i (dP - [w_b]x (Wi + 2 Pi))
// with w_b = C_i^T w_ie and the preintegrated moments
//   dV = int u,  dP = int dV,  W = int tau u,  Wi = int W,  Pi = int dP       (over [0, T]).
// dR, dV, dP carry first-order bias Jacobians (the factor corrects them for the current bias
// without re-integrating); W, Wi, Pi enter multiplied by w_ie and need none.
// Between samples the rate and specific force are linear in time (as Strapdown::stepBetween):
// Bortz rotation vector with the coning term, u trapezoidal.
//
// Covariance of [dphi, dV, dP] (9x9, rad, m/s, m) from the white noise of the gyro (N_g,
// rad/sqrt(s)) and accelerometer (N_a, m/s/sqrt(s)), discrete per-step variances N^2 / dt,
// propagated as in Forster's eq. (62).
#include "slipguard/core/time.h"
#include "slipguard/ins/strapdown.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace slipguard::ins {

/// Gyro bias (rad/s) then accelerometer bias (m/s^2), body frame.
using ImuBias = Eigen::Matrix<double, 6, 1>;

struct PreintegrationNoise {
  Eigen::Vector3d gyroWhite = Eigen::Vector3d::Zero();   // rad/sqrt(s), per body axis
  Eigen::Vector3d accelWhite = Eigen::Vector3d::Zero();  // m/s/sqrt(s)
};

/// The ECEF state a preintegration predicts: position, velocity, attitude body->ECEF.
struct PredictedState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

class ImuPreintegration {
 public:
  using Matrix9 = Eigen::Matrix<double, 9, 9>;

  ImuPreintegration() = default;
  /// `bias` is the linearisation point: the bias subtracted from every sample.
  ImuPreintegration(const ImuBias& bias, const PreintegrationNoise& noise);

  /// Adds the interval from sample a to sample b (b.t > a.t, else slipguard::Error).
  void integrate(const InertialSample& a, const InertialSample& b);

  double duration() const { return duration_; }
  const ImuBias& bias() const { return bias_; }
  const Eigen::Quaterniond& deltaRotation() const { return dR_; }
  const Eigen::Vector3d& deltaVelocity() const { return dV_; }
  const Eigen::Vector3d& deltaPosition() const { return dP_; }
  /// The Earth-rotation moments W, Wi, Pi of the header.
  const Eigen::Vector3d& momentW() const { return W_; }
  const Eigen::Vector3d& momentWi() const { return Wi_; }
  const Eigen::Vector3d& momentPi() const { return Pi_; }
  const Eigen::Matrix3d& dR_dbg() const { return dR_dbg_; }
  const Eigen::Matrix3d& dV_dbg() const { return dV_dbg_; }
  const Eigen::Matrix3d& dV_dba() const { return dV_dba_; }
  const Eigen::Matrix3d& dP_dbg() const { return dP_dbg_; }
  const Eigen::Matrix3d& dP_dba() const { return dP_dba_; }
  /// Covariance of [dphi, dV, dP].
  const Matrix9& covariance() const { return covariance_; }

  /// The state at t_j from the state at t_i (p_i, v_i, q_i), with `gravity` (ECEF, m/s^2) taken
  /// constant over the interval and the bias `bias` (first-order corrected from bias()).
  PredictedState predict(const Eigen::Vector3d& p_i, const Eigen::Vector3d& v_i, const Eigen::Quaterniond& q_i,
                         const Eigen::Vector3d& gravity, const ImuBias& bias) const;

 private:
  ImuBias bias_ = ImuBias::Zero();
  PreintegrationNoise noise_;
  double duration_ = 0.0;
  Eigen::Quaterniond dR_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d dV_ = Eigen::Vector3d::Zero(), dP_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d W_ = Eigen::Vector3d::Zero(), Wi_ = Eigen::Vector3d::Zero(), Pi_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d dR_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dV_dbg_ = Eigen::Matrix3d::Zero(), dV_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dP_dbg_ = Eigen::Matrix3d::Zero(), dP_dba_ = Eigen::Matrix3d::Zero();
  Matrix9 covariance_ = Matrix9::Zero();
};

/// Linear interpolation of rate and specific force at t (a.t <= t <= b.t).
InertialSample interpolateSample(const InertialSample& a, const InertialSample& b, const GpsTime& t);

/// Preintegrates time-ordered `samples` over [t0, t1], interpolating a sample at each end where
/// t0 or t1 falls between samples. Throws slipguard::Error when the samples do not cover
/// [t0, t1] or t1 <= t0.
ImuPreintegration preintegrate(const std::vector<InertialSample>& samples, const GpsTime& t0, const GpsTime& t1,
                               const ImuBias& bias, const PreintegrationNoise& noise);

}  // namespace slipguard::ins
