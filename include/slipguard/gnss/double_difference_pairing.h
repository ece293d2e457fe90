#pragma once
// Rover and base observation files read side by side: each rover epoch is paired with the
// base epoch of the same time (within a tolerance, as receiver clocks tag epochs a few ms off
// the nominal second). Rover epochs without a base epoch are counted and skipped -- or, with an
// interpolator (a base slower than the rover: a CORS every 30 s), given the base epoch it makes
// from the base epochs just before and after them (base_interpolation.h), where those are at
// most maxGap apart, and those before the base's first epoch or after its last within maxGap / 2
// the nearest base epoch held (the interpolator with both ends the same); base epochs without a
// rover one (a faster base) are passed over. Both files
// stream: constant memory (the base file is read one epoch ahead of the rover).
#include "slipguard/gnss/rinex_obs_reader.h"

#include <functional>

namespace slipguard::gnss {

class EpochPairReader {
 public:
  /// The base epoch at a time between two base epochs (before, after, t).
  using Interpolator = std::function<ObservationEpoch(const ObservationEpoch&, const ObservationEpoch&, const GpsTime&)>;

  /// The readers must outlive this object.
  EpochPairReader(RinexObsReader& rover, RinexObsReader& base, double tolerance = 0.025);
  /// Rover epochs between two base epochs at most `maxGap` s apart get `interpolator`'s epoch.
  void interpolateBase(Interpolator interpolator, double maxGap);

  /// The next rover epoch that has a base epoch; false when either file ends.
  bool next(ObservationEpoch& rover, ObservationEpoch& base);

  std::size_t pairs() const { return pairs_; }
  /// Of the pairs, those whose base epoch was interpolated.
  std::size_t interpolatedPairs() const { return interpolated_; }
  /// The last pair's base age: 0 for a base epoch of its own, else the time to the nearer of the
  /// two base epochs it was interpolated from (s).
  double lastBaseAge() const { return lastBaseAge_; }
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
  ObservationEpoch baseEpoch_, previousBase_;
  bool haveBase_ = false, havePreviousBase_ = false, baseDone_ = false;
  Interpolator interpolator_;
  double maxGap_ = 0;
  double lastBaseAge_ = 0;
  std::size_t interpolated_ = 0;
  ObservationEpoch unpairedRover_;
  bool haveUnpairedRover_ = false;
  bool started_ = false;
  std::size_t pairs_ = 0, unmatched_ = 0;
};

}  // namespace slipguard::gnss
