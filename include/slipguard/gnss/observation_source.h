#pragma once
// Where a receiver's observation epochs come from, whatever carries them: a RINEX file
// (rinex_obs_reader.h) or a live or recorded RTCM 3 / UBX stream (observation_stream.h). The
// pairing of rover and base (double_difference_pairing.h) reads both through this.
#include "slipguard/gnss/types.h"

#include <chrono>
#include <optional>
#include <string>

namespace slipguard::gnss {

class ObservationSource {
 public:
  enum class Fetch { Epoch, NotYet, End };
  using Clock = std::chrono::steady_clock;
  virtual ~ObservationSource() = default;
  /// Types, interval, approximate position...: a stream's are made from its first epochs.
  virtual const ObservationHeader& header() const = 0;
  /// The next epoch, waiting at most `waitS` for a live stream (NotYet when none came by then;
  /// a file never says NotYet); End at the end of the data.
  virtual Fetch fetch(ObservationEpoch& epoch, double waitS) = 0;
  virtual const std::string& name() const = 0;
  /// When the last byte of the epoch last fetched arrived (live streams; none for files).
  virtual std::optional<Clock::time_point> arrivalOfLast() const { return std::nullopt; }
  /// The next epoch however long it takes; false at the end.
  bool next(ObservationEpoch& epoch) { return fetch(epoch, kForever) == Fetch::Epoch; }

  static constexpr double kForever = 1e9;
};

}  // namespace slipguard::gnss
