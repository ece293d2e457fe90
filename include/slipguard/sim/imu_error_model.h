#pragma once
// One simulated IMU's errors, drawn once per run from its model spec and the seed:
//   measured = (I + S + M) * true + b_turn_on + b_instability(t) + white
// with S diagonal scale errors and M off-diagonal misalignment (small-angle), then quantised to
// integer counts and clipped at the part's range (int16 for the MPU6050). The calibration it
// reports (calib_imuN.yaml, "corrected = M_cal * (raw - bias)") holds the turn-on bias as a
// calibration would have measured it on an earlier run: true bias minus the run-to-run change.
// Scale and misalignment stay uncalibrated (M_cal = identity), as after a bias-only calibration.
// What remains in the output once calib_imuN.yaml is applied is then
//   corrected = (I + S + M) * true + residual + white,  residual = run-to-run + b_instability(t) + step
// (step: an injected bias-step fault, addBiasStep); residualGyroBias/AccelBias give it.
//
// The error model is the simulator's own and uses nothing of imu/ (the estimator's side) on
// purpose: tests compare the estimator against it, and a shared bug would cancel out. Only the
// file format is shared: the calibration it reports is an imu::ImuCalibration, written by
// imu::writeImuCalibration like every other calibration file.
#include "slipguard/imu/calibration.h"
#include "slipguard/sim/bias_instability.h"
#include "slipguard/sim/imu_model.h"

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace slipguard::sim {

/// A measured sample in SI (sensor frame) and, when the model quantises, in counts.
struct ImuSample {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  Eigen::Matrix<std::int32_t, 3, 1> gyroCounts = Eigen::Matrix<std::int32_t, 3, 1>::Zero();
  Eigen::Matrix<std::int32_t, 3, 1> accelCounts = Eigen::Matrix<std::int32_t, 3, 1>::Zero();
  bool saturated = false;
};

class ImuErrorModel {
 public:
  /// `enabled` = false gives an ideal sensor (no errors, no quantisation: SI output).
  ImuErrorModel(const ImuModelSpec& spec, bool enabled, double sampleInterval, std::uint64_t seed);

  /// Applies the errors to one true reading; call once per sample, in time order.
  ImuSample measure(const Eigen::Vector3d& trueGyro, const Eigen::Vector3d& trueAccel);

  /// Adds a bias step (sensor frame, SI) to every sample from the next one on (a fault).
  void addBiasStep(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel);

  /// The bias left after the calibration file is applied, in the last sample measured (sensor
  /// frame, SI): run-to-run change + in-run instability + bias steps (steps only when ideal).
  Eigen::Vector3d residualGyroBias() const;
  Eigen::Vector3d residualAccelBias() const;

  /// What a calibration file for this unit would say (see above).
  const imu::ImuCalibration& calibration() const { return calibration_; }
  bool quantised() const { return enabled_ && spec_.gyro_lsb_per_dps > 0.0 && spec_.accel_lsb_per_g > 0.0; }
  const ImuModelSpec& spec() const { return spec_; }

  // The drawn errors, for tests.
  const Eigen::Vector3d& gyroTurnOnBias() const { return gyroBias_; }
  const Eigen::Vector3d& accelTurnOnBias() const { return accelBias_; }
  const Eigen::Matrix3d& gyroScaleMisalignment() const { return gyroSM_; }
  const Eigen::Matrix3d& accelScaleMisalignment() const { return accelSM_; }

 private:
  ImuModelSpec spec_;
  bool enabled_;
  double dt_;
  std::mt19937_64 rng_;
  Eigen::Vector3d gyroBias_ = Eigen::Vector3d::Zero(), accelBias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyroRunToRun_ = Eigen::Vector3d::Zero(), accelRunToRun_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyroStep_ = Eigen::Vector3d::Zero(), accelStep_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d gyroSM_ = Eigen::Matrix3d::Identity(), accelSM_ = Eigen::Matrix3d::Identity();
  BiasInstabilityProcess gyroBi_[3], accelBi_[3];
  imu::ImuCalibration calibration_;
};

}  // namespace slipguard::sim
