#include "slipguard/ins/preintegration.h"

#include "slipguard/core/earth.h"
#include "slipguard/core/error.h"
#include "slipguard/core/rotations.h"

#include <algorithm>

namespace slipguard::ins {

ImuPreintegration::ImuPreintegration(const ImuBias& bias, const PreintegrationNoise& noise)
    : bias_(bias), noise_(noise) {}

void ImuPreintegration::integrate(const InertialSample& a, const InertialSample& b) {
  const double dt = b.t - a.t;
  if (!(dt > 0.0))
    throw Error("preintegration: IMU samples out of order (" + a.t.toString() + " then " + b.t.toString() + ")");
  const Eigen::Vector3d bg = bias_.head<3>(), ba = bias_.tail<3>();
  const Eigen::Vector3d w0 = a.omega_ib_b - bg, w1 = b.omega_ib_b - bg;
  const Eigen::Vector3d f0 = a.f_b - ba, f1 = b.f_b - ba;

  // Rotation vector of a rate linear in time, with the coning term (as Strapdown::stepBetween).
  const Eigen::Vector3d phi = 0.5 * dt * (w0 + w1) + (dt * dt / 12.0) * w0.cross(w1);
  const Eigen::Matrix3d R0 = dR_.toRotationMatrix();
  const Eigen::Quaterniond dR1 = (dR_ * quaternionExp(phi)).normalized();
  const Eigen::Vector3d u0 = R0 * f0, u1 = dR1 * f1;

  // Noise and bias Jacobians with the mid-interval rotation and specific force.
  const Eigen::Matrix3d Rmid = R0 * so3Exp(0.5 * phi);
  const Eigen::Matrix3d fx = skew(0.5 * (f0 + f1));
  const Eigen::Matrix3d incT = so3Exp(phi).transpose();
  const Eigen::Matrix3d Jr = so3RightJacobian(phi);

  Matrix9 A = Matrix9::Identity();
  A.block<3, 3>(0, 0) = incT;
  A.block<3, 3>(3, 0) = -Rmid * fx * dt;
  A.block<3, 3>(6, 0) = -0.5 * Rmid * fx * dt * dt;
  A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  Eigen::Matrix<double, 9, 3> Bg = Eigen::Matrix<double, 9, 3>::Zero(), Ba = Eigen::Matrix<double, 9, 3>::Zero();
  Bg.block<3, 3>(0, 0) = Jr * dt;
  Ba.block<3, 3>(3, 0) = Rmid * dt;
  Ba.block<3, 3>(6, 0) = 0.5 * Rmid * dt * dt;
  const Eigen::Matrix3d Qg = (noise_.gyroWhite.array().square() / dt).matrix().asDiagonal();
  const Eigen::Matrix3d Qa = (noise_.accelWhite.array().square() / dt).matrix().asDiagonal();
  covariance_ = A * covariance_ * A.transpose() + Bg * Qg * Bg.transpose() + Ba * Qa * Ba.transpose();

  // Bias Jacobians: position first (it uses the old velocity ones), then velocity, rotation.
  dP_dba_ += dV_dba_ * dt - 0.5 * Rmid * dt * dt;
  dP_dbg_ += dV_dbg_ * dt - 0.5 * Rmid * fx * dR_dbg_ * dt * dt;
  dV_dba_ -= Rmid * dt;
  dV_dbg_ -= Rmid * fx * dR_dbg_ * dt;
  dR_dbg_ = incT * dR_dbg_ - Jr * dt;

  // The deltas: u linear in time over the interval, integrated exactly; the Earth-rate moments
  // by the trapezoid (they are multiplied by w_ie = 7.3e-5 rad/s).
  const double tau0 = duration_, tau1 = duration_ + dt;
  const Eigen::Vector3d dV1 = dV_ + 0.5 * dt * (u0 + u1);
  const Eigen::Vector3d dP1 = dP_ + dV_ * dt + dt * dt * (2.0 * u0 + u1) / 6.0;
  const Eigen::Vector3d W1 = W_ + 0.5 * dt * (tau0 * u0 + tau1 * u1);
  Pi_ += 0.5 * dt * (dP_ + dP1);
  Wi_ += 0.5 * dt * (W_ + W1);
  dV_ = dV1;
  dP_ = dP1;
  W_ = W1;
  dR_ = dR1;
  duration_ = tau1;
}

PredictedState ImuPreintegration::predict(const Eigen::Vector3d& p_i, const Eigen::Vector3d& v_i,
                                          const Eigen::Quaterniond& q_i, const Eigen::Vector3d& gravity,
                                          const ImuBias& bias) const {
  const Eigen::Vector3d dbg = bias.head<3>() - bias_.head<3>(), dba = bias.tail<3>() - bias_.tail<3>();
  const Eigen::Quaterniond dR = dR_ * quaternionExp(dR_dbg_ * dbg);
  const Eigen::Vector3d dV = dV_ + dV_dbg_ * dbg + dV_dba_ * dba;
  const Eigen::Vector3d dP = dP_ + dP_dbg_ * dbg + dP_dba_ * dba;
  const Eigen::Vector3d w_ie = earthRotationEcef();
  const Eigen::Matrix3d C_i = q_i.toRotationMatrix();
  const Eigen::Vector3d w_b = C_i.transpose() * w_ie;
  const double T = duration_;
  PredictedState out;
  out.v = v_i + gravity * T - 2.0 * w_ie.cross(v_i * T + 0.5 * gravity * T * T) + C_i * (dV - w_b.cross(W_ + 2.0 * dP_));
  out.p = p_i + v_i * T + 0.5 * gravity * T * T -
          2.0 * w_ie.cross(0.5 * v_i * T * T + gravity * T * T * T / 6.0) + C_i * (dP - w_b.cross(Wi_ + 2.0 * Pi_));
  out.q = (quaternionExp(-w_ie * T) * q_i * dR).normalized();
  return out;
}

InertialSample interpolateSample(const InertialSample& a, const InertialSample& b, const GpsTime& t) {
  const double span = b.t - a.t;
  const double s = span > 0.0 ? (t - a.t) / span : 0.0;
  InertialSample out;
  out.t = t;
  out.omega_ib_b = a.omega_ib_b + s * (b.omega_ib_b - a.omega_ib_b);
  out.f_b = a.f_b + s * (b.f_b - a.f_b);
  return out;
}

ImuPreintegration preintegrate(const std::vector<InertialSample>& samples, const GpsTime& t0, const GpsTime& t1,
                               const ImuBias& bias, const PreintegrationNoise& noise) {
  if (!(t1 - t0 > 0.0)) throw Error("preintegration: empty interval " + t0.toString() + " to " + t1.toString());
  if (samples.empty() || samples.front().t - t0 > 0.0 || t1 - samples.back().t > 0.0)
    throw Error("preintegration: the IMU samples do not cover " + t0.toString() + " to " + t1.toString());
  // First sample after t0 (samples are time ordered).
  auto after = std::upper_bound(samples.begin(), samples.end(), t0,
                                [](const GpsTime& t, const InertialSample& s) { return t - s.t < 0.0; });
  ImuPreintegration p(bias, noise);
  InertialSample previous = after == samples.begin() ? *after : interpolateSample(*(after - 1), *after, t0);
  previous.t = t0;
  for (auto it = after; it != samples.end(); ++it) {
    if (it->t - t1 >= 0.0) {
      const InertialSample end = interpolateSample(*(it - 1), *it, t1);
      if (t1 - previous.t > 0.0) p.integrate(previous, end);
      return p;
    }
    if (it->t - previous.t > 0.0) p.integrate(previous, *it);
    previous = *it;
  }
  // t1 equals the last sample's time exactly and was handled above; anything else is uncovered.
  throw Error("preintegration: the IMU samples end before " + t1.toString());
}

}  // namespace slipguard::ins
