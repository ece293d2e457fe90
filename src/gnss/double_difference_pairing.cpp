#include "slipguard/gnss/double_difference_pairing.h"

namespace slipguard::gnss {

EpochPairReader::EpochPairReader(RinexObsReader& rover, RinexObsReader& base, double tolerance)
    : rover_(rover), base_(base), tolerance_(tolerance) {}

bool EpochPairReader::next(ObservationEpoch& rover, ObservationEpoch& base) {
  if (!started_) {
    haveBase_ = base_.next(baseEpoch_);
    started_ = true;
  }
  while (haveBase_ && rover_.next(rover)) {
    // Pass base epochs that are older than this rover epoch.
    while (haveBase_ && baseEpoch_.time < rover.time - tolerance_) haveBase_ = base_.next(baseEpoch_);
    if (!haveBase_) {
      ++unmatched_;
      unpairedRover_ = rover;
      haveUnpairedRover_ = true;
      return false;
    }
    if (baseEpoch_.time - rover.time > tolerance_) {
      ++unmatched_;  // the base has no epoch at this time
      continue;
    }
    base = baseEpoch_;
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
