#include "slipguard/sim/imu_error_model.h"

#include "slipguard/core/constants.h"

#include <cmath>
#include <limits>

namespace slipguard::sim {
namespace {

Eigen::Matrix3d drawScaleMisalignment(const TriadErrorSpec& s, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) += (i == j ? s.scale_sigma : s.misalignment_sigma) * n01(rng);
  return m;
}

// Rounds to the nearest count and clips at the part's range and at int16 when the range is
// the int16 full scale.
std::int32_t toCounts(double value, double lsbPerSi, double rangeSi, bool& saturated) {
  double counts = std::round(value * lsbPerSi);
  double limit = 32767.0;
  if (rangeSi > 0.0) limit = std::min(limit, std::floor(rangeSi * lsbPerSi));
  if (counts > limit) counts = limit, saturated = true;
  if (counts < -limit - 1.0) counts = -limit - 1.0, saturated = true;
  return static_cast<std::int32_t>(counts);
}

}  // namespace

ImuErrorModel::ImuErrorModel(const ImuModelSpec& spec, bool enabled, double sampleInterval,
                             std::uint64_t seed)
    : spec_(spec), enabled_(enabled), dt_(sampleInterval), rng_(seed) {
  if (!enabled_) return;
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int a = 0; a < 3; ++a) {
    gyroBias_[a] = spec.gyro.turn_on_bias_mean[a] + spec.gyro.turn_on_bias_sigma * n01(rng_);
    accelBias_[a] = spec.accel.turn_on_bias_mean[a] + spec.accel.turn_on_bias_sigma * n01(rng_);
    gyroRunToRun_[a] = spec.gyro.run_to_run_sigma * n01(rng_);
    accelRunToRun_[a] = spec.accel.run_to_run_sigma * n01(rng_);
  }
  gyroSM_ = drawScaleMisalignment(spec.gyro, rng_);
  accelSM_ = drawScaleMisalignment(spec.accel, rng_);
  for (int a = 0; a < 3; ++a) {
    gyroBi_[a] = BiasInstabilityProcess(spec.gyro.bias_instability[a], spec.gyro.white[a], dt_, rng_);
    accelBi_[a] = BiasInstabilityProcess(spec.accel.bias_instability[a], spec.accel.white[a], dt_, rng_);
  }
  calibration_.gyroBias = gyroBias_ - gyroRunToRun_;
  calibration_.accelBias = accelBias_ - accelRunToRun_;
}

void ImuErrorModel::addBiasStep(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel) {
  gyroStep_ += gyro;
  accelStep_ += accel;
}

Eigen::Vector3d ImuErrorModel::residualGyroBias() const {
  Eigen::Vector3d b = gyroStep_;
  if (enabled_)
    for (int a = 0; a < 3; ++a) b[a] += gyroRunToRun_[a] + gyroBi_[a].value();
  return b;
}

Eigen::Vector3d ImuErrorModel::residualAccelBias() const {
  Eigen::Vector3d b = accelStep_;
  if (enabled_)
    for (int a = 0; a < 3; ++a) b[a] += accelRunToRun_[a] + accelBi_[a].value();
  return b;
}

ImuSample ImuErrorModel::measure(const Eigen::Vector3d& trueGyro, const Eigen::Vector3d& trueAccel) {
  ImuSample s;
  if (!enabled_) {
    s.gyro = trueGyro + gyroStep_;
    s.accel = trueAccel + accelStep_;
    return s;
  }
  std::normal_distribution<double> n01(0.0, 1.0);
  // White noise of density N sampled at dt has standard deviation N / sqrt(dt).
  const double rootDt = std::sqrt(dt_);
  s.gyro = gyroSM_ * trueGyro + gyroBias_ + gyroStep_;
  s.accel = accelSM_ * trueAccel + accelBias_ + accelStep_;
  for (int a = 0; a < 3; ++a) {
    s.gyro[a] += gyroBi_[a].step(rng_) + spec_.gyro.white[a] / rootDt * n01(rng_);
    s.accel[a] += accelBi_[a].step(rng_) + spec_.accel.white[a] / rootDt * n01(rng_);
  }
  if (quantised()) {
    const double gyroLsb = spec_.gyro_lsb_per_dps / constants::kDegToRad;  // per rad/s
    const double accelLsb = spec_.accel_lsb_per_g / spec_.g0;               // per m/s^2
    for (int a = 0; a < 3; ++a) {
      s.gyroCounts[a] = toCounts(s.gyro[a], gyroLsb, spec_.gyro.range, s.saturated);
      s.accelCounts[a] = toCounts(s.accel[a], accelLsb, spec_.accel.range, s.saturated);
      s.gyro[a] = s.gyroCounts[a] / gyroLsb;
      s.accel[a] = s.accelCounts[a] / accelLsb;
    }
  } else {
    for (int a = 0; a < 3; ++a) {
      if (spec_.gyro.range > 0.0 && std::abs(s.gyro[a]) > spec_.gyro.range)
        s.gyro[a] = std::copysign(spec_.gyro.range, s.gyro[a]), s.saturated = true;
      if (spec_.accel.range > 0.0 && std::abs(s.accel[a]) > spec_.accel.range)
        s.accel[a] = std::copysign(spec_.accel.range, s.accel[a]), s.saturated = true;
    }
  }
  return s;
}

}  // namespace slipguard::sim
