#include "slipguard/graph/imu_session.h"

#include "slipguard/core/error.h"
#include "slipguard/imu/allan_analysis.h"
#include "slipguard/imu/cluster_fusion.h"

#include <algorithm>
#include <cstdio>

namespace slipguard::graph {
namespace {

// A density the Allan analysis could not see (0) would make the bias random-walk factor
// infinitely stiff; this floor (far below any MEMS IMU) keeps it finite.
constexpr double kMinRandomWalk = 1e-9;

ins::InertialSample sampleOf(const imu::FusionResult& r, std::size_t k) {
  ins::InertialSample s;
  s.t = r.epochs[k];
  s.omega_ib_b = r.gyro[k];
  s.f_b = r.accel[k];
  return s;
}

imu::ImuNoiseModel noiseModelOf(const io::SolveConfig& config, const imu::FusionResult& fusion, double rateHz) {
  if (!config.imuNoise.empty()) return imu::readImuNoiseModel(config.imuNoise);
  const std::vector<imu::StaticInterval> stretches = imu::staticStretches(fusion, rateHz, false);  // the longest, as `fuse --noise`
  if (stretches.empty())
    throw Error("no static stretch in the IMU log to measure its noise from: give 'imu_noise: NOISE.yaml' "
                "(slipguard fuse --noise) in the config",
                config.imu);
  return imu::clusterNoiseModel(imu::analyseCluster(fusion, stretches, rateHz), fusion, rateHz, stretches);
}

}  // namespace

const ins::InertialSample& ImuSession::nearest(const GpsTime& t) const {
  auto it = std::lower_bound(samples.begin(), samples.end(), t,
                             [](const ins::InertialSample& s, const GpsTime& x) { return s.t - x < 0.0; });
  if (it == samples.end()) return samples.back();
  if (it != samples.begin() && std::abs((it - 1)->t - t) < std::abs(it->t - t)) --it;
  return *it;
}

bool ImuSession::covers(const GpsTime& a, const GpsTime& b) const {
  for (const auto& [from, to] : gaps)
    if (from - b < 0.0 && a - to < 0.0) return false;  // (from, to) overlaps (a, b)
  return true;
}

ImuSession readImuSession(const io::SolveConfig& config, WarningLog& warnings, const io::ProgressFn& progress,
                          const ImuSessionOptions& options) {
  const imu::ClusterDescription cluster = imu::readClusterDescription(config.cluster);
  imu::FusionOptions fo;
  fo.select = config.imuSelect;
  for (const int id : config.imuSelect) {
    const bool described = std::any_of(cluster.imus.begin(), cluster.imus.end(),
                                       [id](const imu::ImuDescription& d) { return d.id == id; });
    if (!described)
      throw Error("imu_select names IMU " + std::to_string(id) + ", which the cluster description does not have",
                  config.path);
  }
  const imu::ImuLog log = imu::readImuLog(config.imu, warnings, progress);
  if (log.samples.empty()) throw Error("the IMU log has no samples", config.imu);
  imu::FusionResult fusion;
  try {
    fusion = imu::ClusterFusion(cluster, fo).fuseLog(log, warnings);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (IMU log " + config.imu + ", cluster " + config.cluster + ")");
  }

  ImuSession s;
  s.rateHz = cluster.rateHz;
  s.imusFused = fusion.imuIds;
  s.gyroWeight = fusion.gyroWeight;
  s.accelWeight = fusion.accelWeight;
  s.faultsExcluded = static_cast<int>(fusion.faults.size());  // each one already warned about by the fusion
  for (std::size_t k = 0; k < fusion.epochs.size(); ++k) {
    if (!fusion.valid[k]) continue;
    const ins::InertialSample x = sampleOf(fusion, k);
    if (!s.samples.empty() && x.t - s.samples.back().t > options.maxBridgedGapS) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "the fused IMU has a gap of %.2f s from %s (longest bridged: %.2f s)",
                    x.t - s.samples.back().t, s.samples.back().t.toString(2).c_str(), options.maxBridgedGapS);
      if (!options.keepGaps)
        throw Error(std::string(buf) + "; the batch needs the IMU throughout (mode: window goes on across a gap)",
                    config.imu);
      warnings.warn(kWarnImuGap, std::string(buf) + ": the states across it are tied by a motion model, not the IMU",
                    config.imu);
      s.gaps.emplace_back(s.samples.back().t, x.t);
    }
    s.samples.push_back(x);
  }
  if (s.samples.size() < 2) throw Error("the fused IMU has fewer than two usable samples", config.imu);
  // The fused epochs start at the first whole 1/rate after the first raw sample, so a GNSS epoch
  // at the log's first instant would fall just outside; the first and last samples are held
  // for one more interval at each end (what the IMU read then, to within its noise).
  ins::InertialSample before = s.samples.front(), after = s.samples.back();
  before.t = before.t - 1.0 / cluster.rateHz;
  after.t = after.t + 1.0 / cluster.rateHz;
  s.samples.insert(s.samples.begin(), before);
  s.samples.push_back(after);

  s.noiseModel = noiseModelOf(config, fusion, cluster.rateHz);
  s.noise.gyroWhite = s.noiseModel.gyroWhite;
  s.noise.accelWhite = s.noiseModel.accelWhite;
  if (!(s.noise.gyroWhite.minCoeff() > 0) || !(s.noise.accelWhite.minCoeff() > 0))
    throw Error("the IMU noise model has a zero white noise", config.imuNoise.empty() ? config.imu : config.imuNoise);
  s.gyroRandomWalk = s.noiseModel.gyroBiasRandomWalk.cwiseMax(kMinRandomWalk);
  s.accelRandomWalk = s.noiseModel.accelBiasRandomWalk.cwiseMax(kMinRandomWalk);
  s.leverArm = cluster.leverArmAntennaM - fusion.positionM;
  return s;
}

}  // namespace slipguard::graph
