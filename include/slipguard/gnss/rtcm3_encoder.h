#pragma once
// Observation epochs and a base position to RTCM 3 messages (the decoder's inverse,
// rtcm3_reader.h): MSM7 (1077 GPS, 1087 GLONASS, 1097 Galileo, 1117 QZSS, 1127 BeiDou; RTCM
// 10403.3 section 3.5.16) and 1005 / 1006 (DF025-DF028); the ephemeris messages are in
// rtcm3_ephemeris.h.
// MSM7 carries the carrier as a phase range within +-2^-8 ms (1171 m) of the satellite's rough
// range, so an integer number of cycles, fixed where an arc starts (a slip flag, the first
// carrier, or a drift beyond that window, which then starts a new arc flagged as a slip), is
// subtracted from each arc: the decoded carrier equals the input up to that integer per arc.
// The lock time DF407 counts from the arc's start; DF420 is LLI bit 1. Signals without an MSM
// signal ID, GLONASS carriers without a channel and values outside a field's range are sent as
// "not available" and counted.
#include "slipguard/gnss/ephemeris.h"
#include "slipguard/gnss/rtcm3_ephemeris.h"  // the ephemeris messages 1019-1046
#include "slipguard/gnss/rtcm3_reader.h"
#include "slipguard/gnss/types.h"

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace slipguard::gnss {

class Rtcm3MsmEncoder {
 public:
  explicit Rtcm3MsmEncoder(int station = 0, std::map<int, int> glonassChannels = {})
      : station_(station), glonassChannels_(std::move(glonassChannels)) {}
  /// The MSM7 messages (payloads, unframed) of one epoch, one or more per system (more when a
  /// system's satellites x signals exceed the 64 cells), all but the last with DF393 set.
  std::vector<std::vector<std::uint8_t>> encode(const ObservationEpoch& epoch);
  /// Values not sent: no signal ID, no GLONASS channel, or out of the field's range.
  std::size_t dropped() const { return dropped_; }

 private:
  struct Arc {
    double offsetCycles = 0.0;
    GpsTime start;
    bool open = false;
  };
  std::vector<std::uint8_t> encodeGroup(const ObservationEpoch& epoch, GnssSystem system,
                                        const std::vector<const SatelliteObservation*>& sats,
                                        const std::vector<int>& signalIds, bool moreFollow);
  int station_;
  std::map<int, int> glonassChannels_;
  std::map<std::pair<SatId, std::string>, Arc> arcs_;
  std::size_t dropped_ = 0;
};

/// The DF407 indicator for a lock time (the largest whose minimum lock time does not exceed it).
int rtcm3LockTimeIndicator(double lockSeconds);
/// 1005 (or 1006 when `withHeight`) of a base position.
std::vector<std::uint8_t> encodeRtcm3BasePosition(const Rtcm3BasePosition& base, bool withHeight);

}  // namespace slipguard::gnss
