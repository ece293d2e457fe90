#pragma once
// Geometric range and range rate from a receiver to a satellite, with the Earth's rotation
// during the signal's flight (the Sagnac correction), templated for Ceres' automatic
// differentiation. Shared by the double-differenced code, carrier and Doppler factors.
//
// The satellite position s is given in the ECEF frame of its transmit time, the receiver
// position p in the ECEF frame of the reception time. During the flight time tau = rho / c the
// Earth turns by omega_e * tau about z, which to first order adds (RTKLIB geodist)
//
//   rho(s, p) = |s - p| + (omega_e / c) (s_x p_y - s_y p_x).
//
// Its exact time derivative, with s' = satellite velocity and v = receiver velocity, and
// e = (s - p) / |s - p| the line of sight:
//
//   rho'(s, s', p, v) = e . (s' - v) + (omega_e / c) (s'_x p_y + s_x v_y - s'_y p_x - s_y v_x).
//
// The templates serve automatic differentiation (the tests' reference); the double overloads
// with gradients serve the analytic cost functions the solver uses (the sliding window with the
// IMU cluster spent half the time in Jacobians with Jets).
#include "slipguard/core/constants.h"

#include <Eigen/Core>

#include <cmath>

namespace slipguard::factors {

/// Range (m) from the receiver position p[3] (ECEF) to the satellite at `sat` (ECEF of its
/// transmit time), including the Sagnac term.
template <typename T>
T sagnacRange(const Eigen::Vector3d& sat, const T* p) {
  using std::sqrt;
  constexpr double kOmegaOverC = constants::kEarthRotationRate / constants::kSpeedOfLight;
  const T dx = sat.x() - p[0];
  const T dy = sat.y() - p[1];
  const T dz = sat.z() - p[2];
  const T geometric = sqrt(dx * dx + dy * dy + dz * dz);
  return geometric + kOmegaOverC * (sat.x() * p[1] - sat.y() * p[0]);
}

/// Range rate (m/s) between the receiver at p[3] moving with v[3] and the satellite at `sat`
/// moving with `satVel` (ECEF), including the rate of the Sagnac term.
template <typename T>
T sagnacRangeRate(const Eigen::Vector3d& sat, const Eigen::Vector3d& satVel, const T* p, const T* v) {
  using std::sqrt;
  constexpr double kOmegaOverC = constants::kEarthRotationRate / constants::kSpeedOfLight;
  const T dx = sat.x() - p[0];
  const T dy = sat.y() - p[1];
  const T dz = sat.z() - p[2];
  const T geometric = sqrt(dx * dx + dy * dy + dz * dz);
  const T lineOfSightRate = (dx * (satVel.x() - v[0]) + dy * (satVel.y() - v[1]) + dz * (satVel.z() - v[2])) / geometric;
  return lineOfSightRate +
         kOmegaOverC * (satVel.x() * p[1] + sat.x() * v[1] - satVel.y() * p[0] - sat.y() * v[0]);
}

/// The range of sagnacRange with its gradient d rho / d p (the analytic factors' Jacobians):
/// -e plus the Sagnac term's (omega_e / c) (-s_y, s_x, 0).
inline double sagnacRange(const Eigen::Vector3d& sat, const double* p, Eigen::Vector3d& dp) {
  constexpr double kOmegaOverC = constants::kEarthRotationRate / constants::kSpeedOfLight;
  const Eigen::Vector3d d = sat - Eigen::Map<const Eigen::Vector3d>(p);
  const double geometric = d.norm();
  dp = -d / geometric + kOmegaOverC * Eigen::Vector3d(-sat.y(), sat.x(), 0.0);
  return geometric + kOmegaOverC * (sat.x() * p[1] - sat.y() * p[0]);
}

/// The range rate of sagnacRangeRate with its gradients: with d = s - p, w = s' - v, R = |d|,
///   d rho' / d p = -w / R + (d . w) d / R^3 + (omega_e / c) (-s'_y, s'_x, 0),
///   d rho' / d v = -d / R + (omega_e / c) (-s_y, s_x, 0).
inline double sagnacRangeRate(const Eigen::Vector3d& sat, const Eigen::Vector3d& satVel, const double* p,
                              const double* v, Eigen::Vector3d& dp, Eigen::Vector3d& dv) {
  constexpr double kOmegaOverC = constants::kEarthRotationRate / constants::kSpeedOfLight;
  const Eigen::Vector3d d = sat - Eigen::Map<const Eigen::Vector3d>(p);
  const Eigen::Vector3d w = satVel - Eigen::Map<const Eigen::Vector3d>(v);
  const double range = d.norm(), lineOfSightRate = d.dot(w) / range;
  dp = -w / range + lineOfSightRate * d / (range * range) + kOmegaOverC * Eigen::Vector3d(-satVel.y(), satVel.x(), 0.0);
  dv = -d / range + kOmegaOverC * Eigen::Vector3d(-sat.y(), sat.x(), 0.0);
  return lineOfSightRate + kOmegaOverC * (satVel.x() * p[1] + sat.x() * v[1] - satVel.y() * p[0] - sat.y() * v[0]);
}

/// The two satellites of one double difference, at the rover's transmit times (ECEF, m and
/// m/s): `sat` is the non-reference satellite, `ref` the reference satellite of its group.
/// Velocities are needed by the Doppler factor only.
struct DdSatellites {
  Eigen::Vector3d sat = Eigen::Vector3d::Zero();
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  Eigen::Vector3d satVelocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d refVelocity = Eigen::Vector3d::Zero();
};

}  // namespace slipguard::factors
