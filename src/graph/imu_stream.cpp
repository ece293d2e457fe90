#include "slipguard/graph/imu_stream.h"

#include "slipguard/core/error.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace slipguard::graph {

ImuStream::ImuStream(const io::SolveConfig& config, WarningLog& warnings, const ImuStreamOptions& options)
    : config_(config), warnings_(warnings), options_(options), cluster_(imu::readClusterDescription(config.cluster)) {
  imu::StreamingFusionOptions so;
  so.fusion = fusionOptionsOf(config, cluster_);
  so.leadingS = options.leadingS;
  so.chunkS = options.chunkS;
  reader_ = std::make_unique<imu::ImuLogReader>(config.imu, warnings, true);  // a cut-off last row: warned
  fusion_ = std::make_unique<imu::StreamingClusterFusion>(cluster_, so, config.imu);
  session_.windowed = true;
  sessionOptions_.maxBridgedGapS = options.maxBridgedGapS;
  sessionOptions_.keepGaps = true;  // the window goes on across a gap (the motion model)
  while (!fusion_->started() && readChunk()) {
  }
  if (!fusion_->started()) throw Error("the IMU log has no samples", config.imu);
  char where[96];
  std::snprintf(where, sizeof where, "the first %.0f s of the IMU log (the window measures the noise there)",
                options.leadingS);
  describeImuSession(session_, config, cluster_, fusion_->leading(), where);
  session_.faultsExcluded = 0;  // counted as the blocks are fused
  while (session_.samples.empty() && readChunk()) {
  }
  if (session_.samples.empty()) throw Error("the fused IMU has fewer than two usable samples", config.imu);
  first_ = session_.samples.front().t;
}

bool ImuStream::readChunk() {
  if (ended_) return false;
  // A chunk of rows: chunkS of every IMU of the cluster.
  const std::size_t rows =
      std::max<std::size_t>(1, static_cast<std::size_t>(options_.chunkS * cluster_.rateHz) * cluster_.imus.size());
  imu::ImuSample row;
  bool more = true;
  try {
    for (std::size_t n = 0; n < rows && (more = reader_->next(row)); ++n) fusion_->push(row, warnings_);
    if (!more) fusion_->finish(warnings_);
    fused_.clear();
    fusion_->fuseSettled(fused_, warnings_);
  } catch (const Error& e) {
    if (!e.file().empty()) throw;  // the log's own errors name their file and line
    throw Error(std::string(e.what()) + " (IMU log " + config_.imu + ", cluster " + config_.cluster + ")");
  }
  take(fused_);
  session_.faultsExcluded = static_cast<int>(fusion_->faults());
  if (fusion_->drained() && !ended_) {
    if (taken_ < 2) throw Error("the fused IMU has fewer than two usable samples", config_.imu);
    ins::InertialSample after = session_.samples.back();  // held one interval on, as readImuSession
    after.t = after.t + 1.0 / cluster_.rateHz;
    session_.samples.push_back(after);
    ended_ = true;
  }
  return !ended_;
}

void ImuStream::take(const std::vector<imu::ImuSample>& fused) {
  for (const imu::ImuSample& f : fused) {
    ins::InertialSample x;
    x.t = f.time;
    x.omega_ib_b = f.gyro;
    x.f_b = f.accel;
    if (!lastFused_) {  // held one interval back, as readImuSession
      ins::InertialSample before = x;
      before.t = before.t - 1.0 / cluster_.rateHz;
      session_.samples.push_back(before);
    }
    const std::size_t gapsBefore = session_.gaps.size();
    appendImuSample(session_, x, lastFused_, sessionOptions_, warnings_, config_.imu);
    gapCount_ += session_.gaps.size() - gapsBefore;
    lastFused_ = x.t;
    ++taken_;
  }
}

void ImuStream::advanceTo(const GpsTime& t) {
  while (!ended_ && (session_.samples.empty() || session_.samples.back().t - t <= 0.0)) {
    readChunk();
    // Before the window's first state (a log that starts long before the GNSS): nothing before
    // the epoch asked for is needed.
    if (!released_) dropBefore(t);
  }
}

void ImuStream::release(const GpsTime& t) {
  released_ = true;
  dropBefore(t);
}

void ImuStream::dropBefore(const GpsTime& t) {
  const GpsTime cut = t - options_.marginS;
  auto& s = session_.samples;
  // The last sample at or before the cut stays (it brackets the cut).
  auto firstAfter = std::upper_bound(s.begin(), s.end(), cut,
                                     [](const GpsTime& x, const ins::InertialSample& v) { return x - v.t < 0.0; });
  if (firstAfter - s.begin() > 1) s.erase(s.begin(), firstAfter - 1);
  auto& g = session_.gaps;
  g.erase(std::remove_if(g.begin(), g.end(), [&](const auto& gap) { return gap.second - s.front().t < 0.0; }), g.end());
}

GpsTime ImuStream::last() const {
  if (!ended_) throw std::logic_error("internal: ImuStream::last() asked for before the IMU log ended");
  return session_.samples.back().t;
}

}  // namespace slipguard::graph
