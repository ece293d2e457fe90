#pragma once
// Rover and base observation files read side by side: each rover epoch is paired with the
// base epoch of the same time (within a tolerance, as receiver clocks tag epochs a few ms off
// the nominal second). Rover epochs without a base epoch are counted and skipped; base epochs
// without a rover one (a faster base) are passed over. Both files stream: constant memory.
#include "slipguard/gnss/rinex_obs_reader.h"

namespace slipguard::gnss {

class EpochPairReader {
 public:
  /// The readers must outlive this object.
  EpochPairReader(RinexObsReader& rover, RinexObsReader& base, double tolerance = 0.025);

  /// The next rover epoch that has a base epoch; false when either file ends.
  bool next(ObservationEpoch& rover, ObservationEpoch& base);

  std::size_t pairs() const { return pairs_; }
  /// The base file ended (next() returned false for that reason, not the rover's end).
  bool baseEnded() const { return started_ && !haveBase_; }
  /// The rover epoch next() had read when the base ended (once), for a reader that goes on
  /// with the rover alone.
  bool takeUnpairedRover(ObservationEpoch& rover);
  /// Rover epochs passed over for lack of a base epoch at their time.
  std::size_t unmatchedRoverEpochs() const { return unmatched_; }

 private:
  RinexObsReader& rover_;
  RinexObsReader& base_;
  double tolerance_;
  ObservationEpoch baseEpoch_;
  bool haveBase_ = false;
  ObservationEpoch unpairedRover_;
  bool haveUnpairedRover_ = false;
  bool started_ = false;
  std::size_t pairs_ = 0, unmatched_ = 0;
};

}  // namespace slipguard::gnss
