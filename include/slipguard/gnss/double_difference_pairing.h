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
// A live base (observation_stream.h) may be behind the rover: the pairing waits at most
// `baseWait` s for the base epoch of the rover's time, then holds the newest base epoch it has
// (the interpolator with both ends the same), used with its age up to `maxBaseAge` s; a rover
// epoch with no base epoch that recent is counted and passed over. It never waits for a base
// epoch after the rover's (interpolation uses only base epochs already in).
#include "slipguard/gnss/observation_source.h"

#include <functional>

namespace slipguard::gnss {

class EpochPairReader {
 public:
  /// The base epoch at a time between two base epochs (before, after, t).
  using Interpolator = std::function<ObservationEpoch(const ObservationEpoch&, const ObservationEpoch&, const GpsTime&)>;

  /// The readers must outlive this object.
  EpochPairReader(ObservationSource& rover, ObservationSource& base, double tolerance = 0.025);
  /// Rover epochs between two base epochs at most `maxGap` s apart get `interpolator`'s epoch.
  void interpolateBase(Interpolator interpolator, double maxGap);
  /// A live base: wait at most `baseWait` s for the base epoch of a rover epoch's time, then
  /// hold the newest one (needs the interpolator) if it is at most `maxBaseAge` s old.
  void liveBase(double baseWait, double maxBaseAge) {
    baseWait_ = baseWait;
    maxBaseAge_ = maxBaseAge;
  }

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
  /// Of the pairs, those given an older base epoch because the live base was behind.
  std::size_t lateBasePairs() const { return late_; }

 private:
  void fetchBase(double waitS);

  ObservationSource& rover_;
  ObservationSource& base_;
  double tolerance_;
  ObservationEpoch baseEpoch_, previousBase_;
  bool haveBase_ = false, havePreviousBase_ = false, baseDone_ = false;
  bool baseEnded_ = false;  // the base source said End (a file: whenever haveBase_ is false)
  double baseWait_ = 0, maxBaseAge_ = 0;
  std::size_t late_ = 0;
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
