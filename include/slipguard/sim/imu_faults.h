#pragma once
// The faults of one simulated IMU (board.faults of the scenario), applied sample by sample:
// a bias step is handed to the IMU's error model from its start on (so it goes through
// quantisation and clipping like any bias, and into the bias truth); a stuck IMU repeats its
// last sample before the start (the first sample when the fault starts at 0). A stuck IMU's
// error model keeps running underneath, so its random streams stay those of the healthy run.
#include "slipguard/sim/imu_error_model.h"
#include "slipguard/sim/scenario.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace slipguard::sim {

class ImuFaultInjector {
 public:
  /// The faults of `imu` among `faults`; R_board_sensor turns their board-frame steps into sensor axes.
  ImuFaultInjector(const std::vector<ImuFaultSpec>& faults, int imu, const Eigen::Matrix3d& R_board_sensor);

  /// Before measuring the sample at `t_s` (s since the start): hands due bias steps to `model`.
  void beforeSample(double t_s, ImuErrorModel& model);
  /// The sample as the IMU outputs it at `t_s`: `measured`, or the frozen one once stuck.
  ImuSample output(double t_s, const ImuSample& measured);
  /// True from the stuck fault's start on.
  bool stuck(double t_s) const { return stuckFrom_ && t_s >= *stuckFrom_; }

 private:
  struct Step {
    double start_s;
    Eigen::Vector3d gyro, accel;  // sensor frame
  };
  std::vector<Step> steps_;  // by start time, not yet applied
  std::optional<double> stuckFrom_;
  std::optional<ImuSample> last_;
};

}  // namespace slipguard::sim
