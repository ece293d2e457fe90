#include "slipguard/sim/imu_faults.h"

#include <algorithm>

namespace slipguard::sim {

ImuFaultInjector::ImuFaultInjector(const std::vector<ImuFaultSpec>& faults, int imu, const Eigen::Matrix3d& R_board_sensor) {
  for (const ImuFaultSpec& f : faults) {
    if (f.imu != imu) continue;
    if (f.type == ImuFaultSpec::Type::Stuck) {
      stuckFrom_ = stuckFrom_ ? std::min(*stuckFrom_, f.start_s) : f.start_s;
    } else {
      // board = R_bs * sensor, so a board-frame step is R_bs^T * step in the sensor axes.
      steps_.push_back({f.start_s, R_board_sensor.transpose() * f.gyro_step_rps, R_board_sensor.transpose() * f.accel_step_mps2});
    }
  }
  // Latest first, so due steps come off the back.
  std::stable_sort(steps_.begin(), steps_.end(), [](const Step& a, const Step& b) { return a.start_s > b.start_s; });
}

void ImuFaultInjector::beforeSample(double t_s, ImuErrorModel& model) {
  while (!steps_.empty() && t_s >= steps_.back().start_s) {
    model.addBiasStep(steps_.back().gyro, steps_.back().accel);
    steps_.pop_back();
  }
}

ImuSample ImuFaultInjector::output(double t_s, const ImuSample& measured) {
  if (!stuck(t_s)) {
    last_ = measured;
    return measured;
  }
  if (!last_) last_ = measured;  // stuck from the very first sample
  return *last_;
}

}  // namespace slipguard::sim
