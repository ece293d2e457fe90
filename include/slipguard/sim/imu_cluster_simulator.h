#pragma once
// The IMU side of a scenario: every IMU of the board sampled at rate_hz, each at its own
// timing offset, through its error model; rows in time order, as imu.csv wants them.
#include "slipguard/core/time.h"
#include "slipguard/sim/imu_error_model.h"
#include "slipguard/sim/imu_faults.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/trajectory.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace slipguard::sim {

struct ImuRow {
  GpsTime time;
  int imu = 0;
  ImuSample sample;
};

/// The bias left in one IMU's calibrated output (imu_bias_truth.csv): board frame, SI, at a
/// whole second since the start, as in that IMU's sample of the first sampling period that
/// starts at or after it (its timing offset later). None while the IMU is stuck (its output is
/// frozen: it carries no bias; and NaN would not read as a number in the project's CSV reader).
struct BiasTruthRow {
  GpsTime time;
  int imu = 0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
};

class ImuClusterSimulator {
 public:
  ImuClusterSimulator(const Scenario& scenario, const Trajectory& trajectory);

  /// Calls `sink` for every sample of every IMU from t = 0 to duration_s (the same count for each
  /// IMU: the last ones fall up to one timing offset after the end), in time order; and
  /// `biasSink` (if given) once per whole second for every IMU, in board order.
  void run(const std::function<void(const ImuRow&)>& sink,
           const std::function<void(const BiasTruthRow&)>& biasSink = {});

  const std::vector<ImuErrorModel>& models() const { return models_; }
  /// Timing offset of each IMU (s, whole microseconds), in board order.
  const std::vector<std::int64_t>& timingOffsetsUs() const { return offsetsUs_; }
  std::size_t saturatedSamples() const { return saturated_; }

 private:
  const Scenario& scenario_;
  const Trajectory& trajectory_;
  std::vector<ImuErrorModel> models_;
  std::vector<ImuFaultInjector> faults_;
  std::vector<std::int64_t> offsetsUs_;
  std::size_t saturated_ = 0;
};

/// Time `microseconds` after `start`, exact.
GpsTime addMicroseconds(const GpsTime& start, std::int64_t microseconds);

}  // namespace slipguard::sim
