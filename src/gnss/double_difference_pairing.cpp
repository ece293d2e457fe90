#include "slipguard/gnss/double_difference_pairing.h"

#include <algorithm>

namespace slipguard::gnss {

EpochPairReader::EpochPairReader(ObservationSource& rover, ObservationSource& base, double tolerance)
    : rover_(rover), base_(base), tolerance_(tolerance) {}

void EpochPairReader::interpolateBase(Interpolator interpolator, double maxGap) {
  interpolator_ = std::move(interpolator);
  maxGap_ = maxGap;
}

void EpochPairReader::fetchBase(double waitS) {
  const auto f = base_.fetch(baseEpoch_, waitS);
  haveBase_ = f == ObservationSource::Fetch::Epoch;
  baseEnded_ = f == ObservationSource::Fetch::End;
}

bool EpochPairReader::next(ObservationEpoch& rover, ObservationEpoch& base) {
  using Clock = ObservationSource::Clock;
  if (!started_) {
    fetchBase(baseWait_);
    started_ = true;
  }
  // After the base's end, rover epochs are still read while the last base epoch may be held.
  while ((haveBase_ || !baseEnded_ || (interpolator_ && havePreviousBase_ && !baseDone_)) && rover_.next(rover)) {
    // Pass base epochs that are older than this rover epoch; a live base that has none of this
    // time yet is waited for at most baseWait_ in all.
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(baseWait_));
    for (;;) {
      while (haveBase_ && baseEpoch_.time < rover.time - tolerance_) {
        previousBase_ = std::move(baseEpoch_);
        havePreviousBase_ = true;
        fetchBase(0);
      }
      if (haveBase_ || baseEnded_) break;
      const double left = std::chrono::duration<double>(until - Clock::now()).count();
      if (left <= 0) break;
      fetchBase(left);
    }
    if (!haveBase_ && !baseEnded_) {
      // The live base is behind: its newest epoch, with its age, while that is recent enough.
      if (interpolator_ && havePreviousBase_ && rover.time - previousBase_.time <= maxBaseAge_) {
        base = interpolator_(previousBase_, previousBase_, rover.time);
        lastBaseAge_ = rover.time - previousBase_.time;
        ++interpolated_;
        ++late_;
        ++pairs_;
        return true;
      }
      ++unmatched_;
      continue;
    }
    // After the base's last epoch (or before its first), within half the interpolation gap: the
    // nearest base epoch held, its geometry moved to the rover's time (interpolateBaseEpoch with
    // both ends the same; what the base's clock does meanwhile is common to its satellites).
    const auto hold = [&](const ObservationEpoch& nearest) {
      base = interpolator_(nearest, nearest, rover.time);
      lastBaseAge_ = std::abs(rover.time - nearest.time);
      ++interpolated_;
      ++pairs_;
    };
    if (!haveBase_ && interpolator_ && havePreviousBase_ && rover.time - previousBase_.time <= 0.5 * maxGap_) {
      hold(previousBase_);
      return true;
    }
    if (!haveBase_) {
      baseDone_ = true;
      ++unmatched_;
      unpairedRover_ = rover;
      haveUnpairedRover_ = true;
      return false;
    }
    if (baseEpoch_.time - rover.time > tolerance_) {
      // The base has no epoch at this time: between two of its epochs, interpolated.
      if (interpolator_ && havePreviousBase_ && baseEpoch_.time - previousBase_.time <= maxGap_ + tolerance_) {
        base = interpolator_(previousBase_, baseEpoch_, rover.time);
        lastBaseAge_ = std::min(rover.time - previousBase_.time, baseEpoch_.time - rover.time);
        ++interpolated_;
        ++pairs_;
        return true;
      }
      if (interpolator_ && !havePreviousBase_ && baseEpoch_.time - rover.time <= 0.5 * maxGap_) {
        hold(baseEpoch_);
        return true;
      }
      ++unmatched_;
      continue;
    }
    base = baseEpoch_;
    lastBaseAge_ = 0;
    ++pairs_;
    return true;
  }
  return false;
}

bool EpochPairReader::takeUnpairedRover(ObservationEpoch& rover) {
  if (!haveUnpairedRover_) return false;
  rover = std::move(unpairedRover_);
  haveUnpairedRover_ = false;
  return true;
}

}  // namespace slipguard::gnss
