#include "slipguard/graph/imu_session.h"

#include "slipguard/core/error.h"
#include "slipguard/imu/allan_analysis.h"
#include "slipguard/imu/cluster_fusion.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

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

imu::ImuNoiseModel noiseModelOf(const io::SolveConfig& config, const imu::FusionResult& fusion, double rateHz,
                                const std::string& where) {
  if (!config.imuNoise.empty()) return imu::readImuNoiseModel(config.imuNoise);
  const std::vector<imu::StaticInterval> stretches = imu::staticStretches(fusion, rateHz, false);  // the longest, as `fuse --noise`
  if (stretches.empty())
    throw Error("no static stretch in " + where + " to measure its noise from: give 'imu_noise: NOISE.yaml' "
                "(slipguard fuse --noise) in the config",
                config.imu);
  return imu::clusterNoiseModel(imu::analyseCluster(fusion, stretches, rateHz), fusion, rateHz, stretches);
}

std::string outside(const GpsTime& a, const GpsTime& b, const std::vector<ins::InertialSample>& kept) {
  return "internal: the IMU samples over " + a.toString(3) + " to " + b.toString(3) + " were asked for; the window keeps " +
         (kept.empty() ? std::string("none") : kept.front().t.toString(3) + " to " + kept.back().t.toString(3));
}

}  // namespace

const std::vector<ins::InertialSample>& ImuSession::samplesOver(const GpsTime& a, const GpsTime& b) const {
  if (windowed && (samples.empty() || a - samples.front().t < 0.0 || b - samples.back().t > 0.0))
    throw std::logic_error(outside(a, b, samples));
  return samples;
}

const ins::InertialSample& ImuSession::nearest(const GpsTime& t) const {
  if (windowed) samplesOver(t, t);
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

imu::FusionOptions fusionOptionsOf(const io::SolveConfig& config, const imu::ClusterDescription& cluster) {
  imu::FusionOptions fo;
  fo.select = config.imuSelect;
  for (const int id : config.imuSelect) {
    const bool described = std::any_of(cluster.imus.begin(), cluster.imus.end(),
                                       [id](const imu::ImuDescription& d) { return d.id == id; });
    if (!described)
      throw Error("imu_select names IMU " + std::to_string(id) + ", which the cluster description does not have",
                  config.path);
  }
  return fo;
}

void describeImuSession(ImuSession& s, const io::SolveConfig& config, const imu::ClusterDescription& cluster,
                        const imu::FusionResult& fusion, const std::string& where) {
  s.rateHz = cluster.rateHz;
  s.imusFused = fusion.imuIds;
  s.gyroWeight = fusion.gyroWeight;
  s.accelWeight = fusion.accelWeight;
  s.faultsExcluded = static_cast<int>(fusion.faults.size());  // each one already warned about by the fusion
  s.noiseModel = noiseModelOf(config, fusion, cluster.rateHz, where);
  s.noise.gyroWhite = s.noiseModel.gyroWhite;
  s.noise.accelWhite = s.noiseModel.accelWhite;
  if (!(s.noise.gyroWhite.minCoeff() > 0) || !(s.noise.accelWhite.minCoeff() > 0))
    throw Error("the IMU noise model has a zero white noise", config.imuNoise.empty() ? config.imu : config.imuNoise);
  s.gyroRandomWalk = s.noiseModel.gyroBiasRandomWalk.cwiseMax(kMinRandomWalk);
  s.accelRandomWalk = s.noiseModel.accelBiasRandomWalk.cwiseMax(kMinRandomWalk);
  s.leverArm = cluster.leverArmAntennaM - fusion.positionM;
}

void appendImuSample(ImuSession& s, const ins::InertialSample& x, const std::optional<GpsTime>& previous,
                     const ImuSessionOptions& options, WarningLog& warnings, const std::string& file) {
  if (previous && x.t - *previous > options.maxBridgedGapS) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the fused IMU has a gap of %.2f s from %s (longest bridged: %.2f s)",
                  x.t - *previous, previous->toString(2).c_str(), options.maxBridgedGapS);
    if (!options.keepGaps)
      throw Error(std::string(buf) + "; the batch needs the IMU throughout (mode: window goes on across a gap)", file);
    warnings.warn(kWarnImuGap, std::string(buf) + ": the states across it are tied by a motion model, not the IMU", file);
    s.gaps.emplace_back(*previous, x.t);
  }
  s.samples.push_back(x);
}

ImuSession readImuSession(const io::SolveConfig& config, WarningLog& warnings, const io::ProgressFn& progress,
                          const ImuSessionOptions& options) {
  const imu::ClusterDescription cluster = imu::readClusterDescription(config.cluster);
  const imu::FusionOptions fo = fusionOptionsOf(config, cluster);
  const imu::ImuLog log = imu::readImuLog(config.imu, warnings, progress);
  if (log.samples.empty()) throw Error("the IMU log has no samples", config.imu);
  imu::FusionResult fusion;
  try {
    fusion = imu::ClusterFusion(cluster, fo).fuseLog(log, warnings);
  } catch (const Error& e) {
    throw Error(std::string(e.what()) + " (IMU log " + config.imu + ", cluster " + config.cluster + ")");
  }

  ImuSession s;
  for (std::size_t k = 0; k < fusion.epochs.size(); ++k) {
    if (!fusion.valid[k]) continue;
    const std::optional<GpsTime> previous = s.samples.empty() ? std::nullopt : std::optional<GpsTime>(s.samples.back().t);
    appendImuSample(s, sampleOf(fusion, k), previous, options, warnings, config.imu);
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
  describeImuSession(s, config, cluster, fusion, "the IMU log");
  return s;
}

}  // namespace slipguard::graph
