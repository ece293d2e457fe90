#include "slipguard/imu/cluster_fusion.h"

#include "slipguard/core/error.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace slipguard::imu {

ClusterFusion::ClusterFusion(ClusterDescription cluster, FusionOptions options)
    : cluster_(std::move(cluster)), options_(std::move(options)) {}

FusionResult ClusterFusion::fuseLog(const ImuLog& log, WarningLog& warnings) const {
  return fuse(toBoardFrame(cluster_, log, warnings), warnings);
}

FusionResult ClusterFusion::fuse(const std::map<int, std::vector<BoardSample>>& samples, WarningLog& warnings) const {
  FusionResult r;
  const std::map<int, std::vector<BoardSample>> chosen = chooseImus(samples, warnings);
  for (const auto& [id, s] : chosen) r.imuIds.push_back(id);

  // 1. Resample onto the cluster epochs.
  r.epochs = clusterEpochs(chosen, cluster_.rateHz);
  const double maxGap = options_.maxGapFactor / cluster_.rateHz;
  for (const auto& [id, s] : chosen) {
    const auto stuck = findStuckSamples(s, options_.stuckMinRun, id, warnings);
    r.perImu[id] = resampleOntoEpochs(s, stuck, r.epochs, maxGap, id, warnings);
  }
  estimateParameters(r);
  FusionState state;
  fuseEpochs(r, 0, r.epochs.size(), state, warnings);
  return r;
}

std::map<int, std::vector<BoardSample>> ClusterFusion::chooseImus(const std::map<int, std::vector<BoardSample>>& samples,
                                                                  WarningLog& warnings) const {
  std::vector<int> ids = options_.select;
  if (ids.empty())
    for (const ImuDescription& d : cluster_.imus) ids.push_back(d.id);
  std::map<int, std::vector<BoardSample>> chosen;
  for (int id : ids) {
    cluster_.imu(id);  // throws for an id the cluster does not describe
    auto it = samples.find(id);
    if (it == samples.end() || it->second.empty()) {
      if (!options_.select.empty()) throw Error("IMU " + std::to_string(id) + " was selected but has no samples in the log");
      warnings.warn(kWarnImuGap, "IMU " + std::to_string(id) + " of the cluster has no samples in the log: not fused");
      continue;
    }
    chosen[id] = it->second;
  }
  if (chosen.empty()) throw Error("no IMU of the cluster has samples to fuse", cluster_.path);
  return chosen;
}

void ClusterFusion::estimateParameters(FusionResult& r) const {
  // 2. Noise and weights.
  r.noise = estimateImuNoise(r.perImu);
  double gSum = 0, aSum = 0;
  for (int id : r.imuIds) {
    r.gyroWeight[id] = 1.0 / r.noise[id].gyroVariance.mean();
    r.accelWeight[id] = 1.0 / r.noise[id].accelVariance.mean();
    gSum += r.gyroWeight[id];
    aSum += r.accelWeight[id];
  }
  r.positionM.setZero();
  for (int id : r.imuIds) {
    r.gyroWeight[id] /= gSum;
    r.accelWeight[id] /= aSum;
    r.positionM += r.accelWeight[id] * cluster_.imu(id).positionM;
  }
  r.consistency = options_.consistency;
  bool allCalibrated = true;
  for (int id : r.imuIds) allCalibrated = allCalibrated && cluster_.imu(id).calibration.has_value();
  if (!allCalibrated) {
    // Uncalibrated IMUs differ by their biases (removed as the median residual) and by a few
    // percent of scale and misalignment, which changes with every pose: only gross faults can
    // be told apart from that.
    r.consistency.removeRelativeBias = true;
    r.consistency.gyroRelative *= 10.0;
    r.consistency.accelRelative *= 10.0;
  }
  r.consistency.stuckMinRun = options_.stuckMinRun;
  if (options_.faultDetection) {
    std::map<int, Eigen::Vector3d> leverArm;
    for (int id : r.imuIds) leverArm[id] = cluster_.imu(id).positionM - r.positionM;
    r.consistencyNoise = estimateConsistencyNoise(r.perImu, leverArm, cluster_.rateHz, r.consistency);
  }
}

void ClusterFusion::fuseEpochs(FusionResult& r, std::size_t from, std::size_t to, FusionState& state,
                               WarningLog& warnings) const {
  const std::size_t epochs = r.epochs.size();
  std::map<int, Eigen::Vector3d> leverArm;
  for (int id : r.imuIds) leverArm[id] = cluster_.imu(id).positionM - r.positionM;

  // 3. Fault detection and exclusion.
  if (options_.faultDetection) {
    ConsistencyBlock block;
    block.firstEpoch = state.firstEpoch;
    block.reportFrom = from;
    block.reportTo = to;
    ConsistencyResult c =
        runConsistencyTest(r.perImu, leverArm, cluster_.rateHz, r.consistency, r.consistencyNoise, block, warnings);
    r.excluded = std::move(c.excluded);
    r.faults = std::move(c.faults);
  } else {
    for (int id : r.imuIds) r.excluded[id].assign(epochs, 0);
  }

  // 4. Weighted combination at the centroid, gyro first (its result moves the accelerometers).
  r.gyro.resize(epochs, Eigen::Vector3d::Zero());
  r.accel.resize(epochs, Eigen::Vector3d::Zero());
  r.valid.resize(epochs, 0);
  r.usedCount.resize(epochs, 0);
  std::map<int, std::vector<Eigen::Vector3d>> gyroIn, accelIn;
  for (int id : r.imuIds) gyroIn[id] = r.perImu[id].gyro;
  combine(r, gyroIn, r.gyroWeight, from, to, r.gyro, state.gyro, warnings);
  WarningLog silent;  // the gyro pass already reported the epochs without IMUs
  silent.setSink(nullptr);
  if (to < epochs) {
    // The epoch after the block, for the rate derivative at its last epoch: on a copy of the
    // state (the next block combines it for real, from the same state).
    FusionState::RelativeBias ahead = state.gyro;
    combine(r, gyroIn, r.gyroWeight, to, to + 1, r.gyro, ahead, silent);
  }
  for (int id : r.imuIds) {
    const Eigen::Vector3d lever = leverArm[id];
    std::vector<Eigen::Vector3d>& moved = accelIn[id];
    moved = r.perImu[id].accel;
    for (std::size_t k = from; k < to; ++k) {
      if (!r.valid[k]) continue;
      const std::size_t a = (k > 0 && r.valid[k - 1]) ? k - 1 : k;
      const std::size_t b = (k + 1 < epochs && r.valid[k + 1]) ? k + 1 : k;
      const Eigen::Vector3d w = r.gyro[k];
      const Eigen::Vector3d wd = b > a ? Eigen::Vector3d((r.gyro[b] - r.gyro[a]) * cluster_.rateHz / static_cast<double>(b - a))
                                       : Eigen::Vector3d::Zero();
      moved[k] -= wd.cross(lever) + w.cross(w.cross(lever));
    }
  }
  combine(r, accelIn, r.accelWeight, from, to, r.accel, state.accel, silent);
}

void ClusterFusion::combine(FusionResult& r, const std::map<int, std::vector<Eigen::Vector3d>>& x,
                            const std::map<int, double>& weight, std::size_t from, std::size_t to,
                            std::vector<Eigen::Vector3d>& out, FusionState::RelativeBias& state,
                            WarningLog& warnings) const {
  // F = F_S + sum_E w_e b_e / (W_S + sum_E w_e): the IMUs E that are out are stood in for by
  // the mean of those in, F_S, plus their relative bias b_e, a running mean of x_e - mean(others)
  // over the last relativeBiasS while they were in.
  // Index-based views: this runs per epoch.
  const std::size_t n = r.imuIds.size();
  std::vector<const EpochSeries*> ser;
  std::vector<const std::vector<std::uint8_t>*> excluded;
  std::vector<const std::vector<Eigen::Vector3d>*> xs;
  std::vector<double> w;
  for (int id : r.imuIds) {
    ser.push_back(&r.perImu.at(id));
    excluded.push_back(&r.excluded.at(id));
    xs.push_back(&x.at(id));
    w.push_back(weight.at(id));
  }
  std::vector<Eigen::Vector3d>& bias = state.bias;
  std::vector<long>& count = state.count;
  bias.resize(n, Eigen::Vector3d::Zero());
  count.resize(n, 0);
  std::vector<std::uint8_t> isIn(n, 0);
  const double alphaMin = 1.0 / std::max(1.0, options_.relativeBiasS * cluster_.rateHz);
  for (std::size_t k = from; k < to; ++k) {
    double wIn = 0;
    int used = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      isIn[i] = ser[i]->available[k] && !(*excluded[i])[k];
      if (!isIn[i]) continue;
      sum += w[i] * (*xs[i])[k];
      wIn += w[i];
      ++used;
    }
    r.usedCount[k] = used;
    if (used == 0) {
      if (!state.inGap) warnings.warn(kWarnNoImuAtEpoch, "no usable IMU at " + r.epochs[k].toString() + ": epoch not written");
      state.inGap = true;
      r.valid[k] = 0;
      continue;
    }
    state.inGap = false;
    r.valid[k] = 1;
    if (used >= 2) {
      for (std::size_t i = 0; i < n; ++i) {
        if (!isIn[i]) continue;
        const Eigen::Vector3d others = (sum - w[i] * (*xs[i])[k]) / (wIn - w[i]);
        const double alpha = std::max(alphaMin, 1.0 / static_cast<double>(++count[i]));
        bias[i] += alpha * ((*xs[i])[k] - others - bias[i]);
      }
    }
    Eigen::Vector3d standIn = Eigen::Vector3d::Zero();
    double wAll = wIn;
    for (std::size_t i = 0; i < n; ++i) {
      if (isIn[i] || count[i] == 0) continue;
      standIn += w[i] * bias[i];
      wAll += w[i];
    }
    out[k] = sum / wIn + standIn / wAll;
  }
}

std::vector<ImuSample> fusedSamples(const FusionResult& result) {
  std::vector<ImuSample> out;
  out.reserve(result.epochs.size());
  for (std::size_t k = 0; k < result.epochs.size(); ++k) {
    if (!result.valid[k]) continue;
    ImuSample s;
    s.time = result.epochs[k];
    s.imu = 0;
    s.gyro = result.gyro[k];
    s.accel = result.accel[k];
    out.push_back(s);
  }
  return out;
}

}  // namespace slipguard::imu
