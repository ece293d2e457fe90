#include "slipguard/imu/epoch_series.h"

#include <algorithm>
#include <cmath>

namespace slipguard::imu {

std::vector<GpsTime> clusterEpochs(const std::map<int, std::vector<BoardSample>>& samples, double rateHz) {
  std::vector<GpsTime> epochs;
  bool any = false;
  GpsTime first, last;
  for (const auto& [id, s] : samples) {
    if (s.empty()) continue;
    if (!any || s.front().time < first) first = s.front().time;
    if (!any || s.back().time > last) last = s.back().time;
    any = true;
  }
  if (!any) return epochs;
  const double dt = 1.0 / rateHz;
  // Round the start up to the rate's grid within its second (1e-9: a time already on the grid stays).
  const double ticks = std::ceil(first.fraction() * rateHz - 1e-9);
  const GpsTime t0(first.wholeSeconds(), ticks * dt);
  const double span = last - t0;
  if (span < 0) return epochs;
  const long count = static_cast<long>(std::floor(span * rateHz + 1e-9)) + 1;
  epochs.reserve(count);
  for (long k = 0; k < count; ++k) epochs.push_back(t0 + static_cast<double>(k) * dt);
  return epochs;
}

std::vector<std::uint8_t> findStuckSamples(const std::vector<BoardSample>& samples, int minRun, int imuId,
                                           WarningLog& warnings, const std::string& file) {
  std::vector<std::uint8_t> stuck(samples.size(), 0);
  std::size_t runStart = 0;
  auto closeRun = [&](std::size_t endExclusive) {
    if (static_cast<int>(endExclusive - runStart) >= minRun) {
      std::fill(stuck.begin() + runStart, stuck.begin() + endExclusive, 1);
      warnings.warn(kWarnStuckOutput, "IMU " + std::to_string(imuId) + ": output frozen for " +
                                          std::to_string(endExclusive - runStart) + " samples from " +
                                          samples[runStart].time.toString(),
                    file, samples[runStart].line);
    }
  };
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const bool same = samples[i].rawGyro == samples[i - 1].rawGyro && samples[i].rawAccel == samples[i - 1].rawAccel;
    if (!same) {
      closeRun(i);
      runStart = i;
    }
  }
  if (!samples.empty()) closeRun(samples.size());
  return stuck;
}

EpochSeries resampleOntoEpochs(const std::vector<BoardSample>& s, const std::vector<std::uint8_t>& stuck,
                               const std::vector<GpsTime>& epochs, double maxGapS, int imuId, WarningLog& warnings) {
  EpochSeries out;
  const std::size_t n = epochs.size();
  out.gyro.assign(n, Eigen::Vector3d::Zero());
  out.accel.assign(n, Eigen::Vector3d::Zero());
  out.available.assign(n, 0);
  out.stuck.assign(n, 0);
  out.saturated.assign(n, 0);
  out.fraction.assign(n, 0.0);
  if (s.empty()) return out;
  std::size_t j = 0;
  long warnedBracket = -1;
  for (std::size_t k = 0; k < n; ++k) {
    const GpsTime& t = epochs[k];
    // 1 ns tolerance: an epoch built as t0 + k / rate and a sample stamped start + k / Fs can
    // differ by rounding only.
    constexpr double kTolerance = 1e-9;
    if (t - s.front().time < -kTolerance || t - s.back().time > kTolerance) continue;
    while (j + 1 < s.size() && t - s[j + 1].time >= -kTolerance) ++j;
    std::size_t a = j, b = std::min(j + 1, s.size() - 1);
    if (std::fabs(t - s[a].time) <= kTolerance) b = a;  // on a sample: no interpolation needed
    const double span = s[b].time - s[a].time;
    if (span > maxGapS) {
      if (static_cast<long>(a) != warnedBracket) {
        warnings.warn(kWarnImuGap, "IMU " + std::to_string(imuId) + ": no samples for " + std::to_string(span) +
                                       " s after " + s[a].time.toString() + " (excluded meanwhile)", "", s[a].line);
        warnedBracket = static_cast<long>(a);
      }
      continue;
    }
    const double u = span > 0 ? std::clamp((t - s[a].time) / span, 0.0, 1.0) : 0.0;
    out.gyro[k] = (1.0 - u) * s[a].gyro + u * s[b].gyro;
    out.accel[k] = (1.0 - u) * s[a].accel + u * s[b].accel;
    out.fraction[k] = u;
    out.available[k] = 1;
    out.stuck[k] = stuck[a] || stuck[b];
    out.saturated[k] = s[a].saturated || s[b].saturated;
  }
  // Late start or early end: the IMU is missing at the edges of the cluster's time span.
  if (s.front().time - epochs.front() > maxGapS)
    warnings.warn(kWarnImuGap, "IMU " + std::to_string(imuId) + ": starts " + std::to_string(s.front().time - epochs.front()) +
                                   " s after the cluster", "", s.front().line);
  if (epochs.back() - s.back().time > maxGapS)
    warnings.warn(kWarnImuGap, "IMU " + std::to_string(imuId) + ": ends " + std::to_string(epochs.back() - s.back().time) +
                                   " s before the cluster", "", s.back().line);
  return out;
}

}  // namespace slipguard::imu
