#include "slipguard/imu/streaming_fusion.h"

#include "slipguard/core/error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slipguard::imu {
namespace {
WarningLog& silentLog() {
  thread_local WarningLog silent;
  silent.setSink(nullptr);
  return silent;
}
}  // namespace

StreamingClusterFusion::StreamingClusterFusion(ClusterDescription cluster, StreamingFusionOptions options,
                                               std::string logPath)
    : cluster_(std::move(cluster)), options_(std::move(options)), fusion_(cluster_, options_.fusion),
      path_(std::move(logPath)) {}

std::size_t StreamingClusterFusion::contextBefore() const {
  // A failure at k excludes from k - window + 1 to k + hold; the block's first `window` epochs
  // test with a short trailing window and an edge rate derivative.
  const ConsistencyOptions& c = options_.fusion.consistency;
  return static_cast<std::size_t>(std::lround(c.windowS * cluster_.rateHz) + std::lround(c.holdS * cluster_.rateHz) + 2);
}

std::size_t StreamingClusterFusion::contextAfter() const {
  // A failure up to a window later dates the onset back into the block; a stuck run is known
  // after stuckMinRun samples.
  const ConsistencyOptions& c = options_.fusion.consistency;
  return static_cast<std::size_t>(std::lround(c.windowS * cluster_.rateHz) + options_.fusion.stuckMinRun + 2);
}

GpsTime StreamingClusterFusion::epochTime(std::size_t k) const {
  return lead_->epochs.front() + static_cast<double>(k) * (1.0 / cluster_.rateHz);  // as clusterEpochs
}

bool StreamingClusterFusion::wanted(int id) const {
  const std::vector<int>& ids = lead_ ? lead_->imuIds : options_.fusion.select;
  return (!lead_ && ids.empty()) || std::find(ids.begin(), ids.end(), id) != ids.end();
}

void StreamingClusterFusion::push(const ImuSample& row, WarningLog& warnings) {
  if (finished_) throw std::logic_error("StreamingClusterFusion: a row pushed after finish()");
  if (!cluster_.hasImu(row.imu)) {
    if (!unknownWarned_[row.imu])
      warnings.warn(kWarnUnknownImu, "IMU " + std::to_string(row.imu) + " is not in " + cluster_.path + ": its rows are ignored",
                    path_, row.line);
    unknownWarned_[row.imu] = true;
    return;
  }
  if (!wanted(row.imu)) return;
  const BoardSample b = toBoardFrame(cluster_.imu(row.imu), {row}, warnings, path_).front();
  observe(row.imu, b, warnings);
  if (!firstRow_) firstRow_ = row.time;
  if (!lastRow_ || row.time > *lastRow_) lastRow_ = row.time;
  if (lead_) return;
  leadRows_[row.imu].push_back(b);
  const double settle = options_.fusion.maxGapFactor / cluster_.rateHz + 2.0 / cluster_.rateHz;
  if (row.time - *firstRow_ >= options_.leadingS + settle) startFromLeadingStretch(warnings);
}

void StreamingClusterFusion::observe(int id, const BoardSample& b, WarningLog& warnings) {
  ImuTail& t = tails_[id];
  const double maxGap = options_.fusion.maxGapFactor / cluster_.rateHz;
  if (t.last) {
    const BoardSample& previous = t.samples.back();
    const double span = b.time - previous.time;
    if (span > maxGap)
      warnings.warn(kWarnImuGap, "IMU " + std::to_string(id) + ": no samples for " + std::to_string(span) + " s after " +
                                     previous.time.toString() + " (excluded meanwhile)", "", previous.line);
    if (b.rawGyro == previous.rawGyro && b.rawAccel == previous.rawAccel) {
      ++t.stuckRun;
    } else {
      closeStuckRun(id, t, warnings);
      t.stuckRun = 1;
      t.stuckStart = b;
    }
  } else {
    t.first = b.time;
    t.stuckRun = 1;
    t.stuckStart = b;
  }
  t.last = b.time;
  t.samples.push_back(b);
}

void StreamingClusterFusion::closeStuckRun(int id, ImuTail& t, WarningLog& warnings) {
  if (t.stuckRun >= options_.fusion.stuckMinRun)
    warnings.warn(kWarnStuckOutput, "IMU " + std::to_string(id) + ": output frozen for " + std::to_string(t.stuckRun) +
                                        " samples from " + t.stuckStart.time.toString(),
                  "", t.stuckStart.line);
  t.stuckRun = 0;
}

void StreamingClusterFusion::startFromLeadingStretch(WarningLog& warnings) {
  std::map<int, std::vector<BoardSample>> lead;
  for (const auto& [id, rows] : leadRows_)
    for (const BoardSample& b : rows)
      if (b.time - *firstRow_ < options_.leadingS) lead[id].push_back(b);
  leadRows_.clear();
  try {
    fusion_.chooseImus(lead, warnings);  // the IMUs without samples in it: warned, or an error
  } catch (const Error& e) {
    throw Error(e.message() + " (the first " + std::to_string(options_.leadingS) + " s, which the weights come from)",
                e.file().empty() ? path_ : e.file(), e.line());
  }
  lead_ = fusion_.fuse(lead, silentLog());  // its warnings are the rows' own, given as they came
  for (auto it = tails_.begin(); it != tails_.end();)
    it = wanted(it->first) ? std::next(it) : tails_.erase(it);
  const double maxGap = options_.fusion.maxGapFactor / cluster_.rateHz;
  for (const auto& [id, t] : tails_)
    if (*t.first - lead_->epochs.front() > maxGap)
      warnings.warn(kWarnImuGap, "IMU " + std::to_string(id) + ": starts " + std::to_string(*t.first - lead_->epochs.front()) +
                                     " s after the cluster", "", t.samples.front().line);
}

void StreamingClusterFusion::finish(WarningLog& warnings) {
  if (finished_) return;
  finished_ = true;
  if (!lead_ && firstRow_) startFromLeadingStretch(warnings);
  for (auto& [id, t] : tails_) closeStuckRun(id, t, warnings);
  if (!lead_) return;
  GpsTime last = lead_->epochs.front();
  for (const auto& [id, t] : tails_)
    if (*t.last > last) last = *t.last;
  total_ = static_cast<std::size_t>(std::floor((last - lead_->epochs.front()) * cluster_.rateHz + 1e-9)) + 1;
  const double maxGap = options_.fusion.maxGapFactor / cluster_.rateHz;
  for (const auto& [id, t] : tails_)
    if (epochTime(total_ - 1) - *t.last > maxGap)
      warnings.warn(kWarnImuGap, "IMU " + std::to_string(id) + ": ends " + std::to_string(epochTime(total_ - 1) - *t.last) +
                                     " s before the cluster", "", t.samples.back().line);
}

void StreamingClusterFusion::fuseSettled(std::vector<ImuSample>& out, WarningLog& warnings) {
  if (!lead_) return;
  const std::size_t chunk = static_cast<std::size_t>(std::max(1L, std::lround(options_.chunkS * cluster_.rateHz)));
  for (;;) {
    std::size_t limit = total_;
    if (!finished_) {
      // Epochs whose bracketing rows are all in: a dropout of one IMU shows as no row within
      // maxGap (rows of different IMUs come interleaved within a sample or two).
      const double settle = options_.fusion.maxGapFactor / cluster_.rateHz + 2.0 / cluster_.rateHz;
      const double span = (*lastRow_ - lead_->epochs.front()) - settle;
      if (span < 0) return;
      const std::size_t read = static_cast<std::size_t>(std::floor(span * cluster_.rateHz)) + 1;
      limit = read > contextAfter() ? read - contextAfter() : 0;
      if (limit < next_ + chunk) return;
    }
    if (limit <= next_) return;
    fuseBlock(std::min(limit, next_ + chunk), out, warnings);
  }
}

void StreamingClusterFusion::fuseBlock(std::size_t to, std::vector<ImuSample>& out, WarningLog& warnings) {
  const std::size_t from = next_;
  const std::size_t b0 = from > contextBefore() ? from - contextBefore() : 0;
  const std::size_t b1 = finished_ ? std::min(total_, to + contextAfter()) : to + contextAfter();
  FusionResult r;
  r.imuIds = lead_->imuIds;
  r.gyroWeight = lead_->gyroWeight;
  r.accelWeight = lead_->accelWeight;
  r.noise = lead_->noise;
  r.positionM = lead_->positionM;
  r.consistency = lead_->consistency;
  r.consistencyNoise = lead_->consistencyNoise;
  for (std::size_t k = b0; k < b1; ++k) r.epochs.push_back(epochTime(k));
  const double maxGap = options_.fusion.maxGapFactor / cluster_.rateHz;
  for (const auto& [id, t] : tails_) {
    const std::vector<BoardSample> samples(t.samples.begin(), t.samples.end());
    const auto stuck = findStuckSamples(samples, options_.fusion.stuckMinRun, id, silentLog());
    r.perImu[id] = resampleOntoEpochs(samples, stuck, r.epochs, maxGap, id, silentLog());  // warned by observe()
  }
  const std::size_t n = r.epochs.size();
  r.gyro.assign(n, Eigen::Vector3d::Zero());
  r.accel.assign(n, Eigen::Vector3d::Zero());
  r.valid.assign(n, 0);
  r.usedCount.assign(n, 0);
  if (from > b0) {
    r.gyro[from - 1 - b0] = previousGyro_;
    r.valid[from - 1 - b0] = previousValid_;
  }
  state_.firstEpoch = b0;
  fusion_.fuseEpochs(r, from - b0, to - b0, state_, warnings);
  for (std::size_t k = from - b0; k < to - b0; ++k) {
    if (!r.valid[k]) continue;
    ImuSample s;
    s.time = r.epochs[k];
    s.gyro = r.gyro[k];
    s.accel = r.accel[k];
    out.push_back(s);
  }
  previousGyro_ = r.gyro[to - 1 - b0];
  previousValid_ = r.valid[to - 1 - b0];
  faults_ += r.faults.size();
  next_ = to;
  // Keep the raw samples the next block's first epoch (contextBefore() back) and its stuck
  // runs need; the newest always (the next row is compared with it).
  const std::size_t keepFrom = next_ > contextBefore() ? next_ - contextBefore() : 0;
  const GpsTime keep = epochTime(keepFrom) - (maxGap + (options_.fusion.stuckMinRun + 2) / cluster_.rateHz);
  for (auto& [id, t] : tails_)
    while (t.samples.size() > 1 && t.samples[1].time < keep) t.samples.pop_front();
}

}  // namespace slipguard::imu
