#include "slipguard/sim/imu_cluster_simulator.h"

#include "slipguard/sim/imu_kinematics.h"
#include "slipguard/sim/seeds.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace slipguard::sim {

GpsTime addMicroseconds(const GpsTime& start, std::int64_t us) {
  const std::int64_t whole = us >= 0 ? us / 1000000 : -((-us + 999999) / 1000000);
  const std::int64_t rest = us - whole * 1000000;
  return GpsTime(start.wholeSeconds() + whole, start.fraction() + static_cast<double>(rest) * 1e-6);
}

ImuClusterSimulator::ImuClusterSimulator(const Scenario& scenario, const Trajectory& trajectory)
    : scenario_(scenario), trajectory_(trajectory) {
  const BoardSpec& board = scenario.board;
  const double dt = 1.0 / board.rate_hz;
  std::mt19937_64 timing(streamSeed(scenario.seed, kSeedTiming));
  std::uniform_real_distribution<double> offset(0.0, board.max_timing_offset_s);
  for (std::size_t i = 0; i < board.imus.size(); ++i) {
    const SimulatedImu& imu = board.imus[i];
    models_.emplace_back(imu.spec, board.error_model, dt, streamSeed(scenario.seed, kSeedImu, static_cast<std::uint64_t>(imu.id)));
    faults_.emplace_back(board.faults, imu.id, imu.R_board_sensor);
    const double drawn = offset(timing);  // drawn for every IMU so listed offsets do not shift others
    offsetsUs_.push_back(static_cast<std::int64_t>(std::llround((imu.timing_offset_s ? *imu.timing_offset_s : drawn) * 1e6)));
  }
}

void ImuClusterSimulator::run(const std::function<void(const ImuRow&)>& sink,
                              const std::function<void(const BiasTruthRow&)>& biasSink) {
  const BoardSpec& board = scenario_.board;
  const auto periodUs = static_cast<std::int64_t>(std::llround(1e6 / board.rate_hz));
  const auto endUs = static_cast<std::int64_t>(std::llround(scenario_.duration_s * 1e6));
  // Within one period the IMUs fire in order of their offsets (all offsets < one period).
  std::vector<std::size_t> order(board.imus.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return offsetsUs_[a] < offsetsUs_[b]; });
  ImuRow row;
  std::int64_t nextBiasUs = 0;
  for (std::int64_t baseUs = 0; baseUs <= endUs; baseUs += periodUs) {
    for (std::size_t i : order) {
      const std::int64_t us = baseUs + offsetsUs_[i];
      const double t = static_cast<double>(us) * 1e-6;
      const BoardKinematics b = trajectory_.at(t);
      const SimulatedImu& imu = board.imus[i];
      const IdealImuReading ideal = idealImuReading(b, imu.position_m, imu.R_board_sensor);
      row.time = addMicroseconds(scenario_.start, us);
      row.imu = imu.id;
      faults_[i].beforeSample(t, models_[i]);
      row.sample = faults_[i].output(t, models_[i].measure(ideal.gyro, ideal.accel));
      if (row.sample.saturated) ++saturated_;
      sink(row);
    }
    // Every IMU has just measured its first sample at or after these whole seconds.
    for (; nextBiasUs <= baseUs; nextBiasUs += 1000000) {
      if (!biasSink) continue;
      BiasTruthRow truth;
      truth.time = addMicroseconds(scenario_.start, nextBiasUs);
      for (std::size_t i = 0; i < board.imus.size(); ++i) {
        if (faults_[i].stuck(static_cast<double>(baseUs + offsetsUs_[i]) * 1e-6)) continue;
        const Eigen::Matrix3d& R = board.imus[i].R_board_sensor;
        truth.imu = board.imus[i].id;
        truth.gyro = R * models_[i].residualGyroBias();
        truth.accel = R * models_[i].residualAccelBias();
        biasSink(truth);
      }
    }
  }
}

}  // namespace slipguard::sim
