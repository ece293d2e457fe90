#pragma once
// UBX RXM-RAWX (class 0x02, id 0x15; u-blox F9 HPG Interface Description section 3.15.3)
// to an observation epoch: pseudorange, carrier phase, Doppler and C/N0 of every tracked
// signal as RINEX 3 codes, with the loss-of-lock indicator derived from the lock time and the
// half-cycle flags the way RTKLIB 2.4.3 does (so a RINEX file made by convbin compares equal):
//   - a possible slip (LLI bit 0) when the lock time is 0 or drops below the previous
//     epoch's, or the "half cycle subtracted" flag changes; a slip seen while the carrier is
//     invalid is reported on the next valid carrier; and on a signal's first epoch when its
//     carrier is valid there;
//   - half-cycle ambiguity (LLI bit 1) while trkStat says the half cycle is not resolved;
//   - the carrier is left out when trkStat says it is invalid, it reads -0.5 (the receiver's
//     "no phase" value), or its standard deviation index cpStdev exceeds 5 (0.02 m).
#include "slipguard/gnss/types.h"

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace slipguard::gnss {

/// The satellite of a UBX gnssId/svId (Interface Description Appendix B "GNSS identifiers":
/// 0 GPS, 1 SBAS 120-158, 2 Galileo, 3 BeiDou, 5 QZSS 1-10, 6 GLONASS 1-32, 7 NavIC).
/// False for an unknown system or a number outside the RINEX range (GLONASS 255: unknown slot).
bool ubxSatellite(int gnssId, int svId, SatId& sat);
/// Band digit and attribute of a UBX sigId as a RINEX 3 code suffix ("1C", "2L", "7Q"; the
/// Interface Description's signal table), or "" for a signal slipguard does not map.
std::string ubxSignalCode(int gnssId, int sigId);

class UbxRawxDecoder {
 public:
  /// Decodes one RXM-RAWX payload into `epoch`. Returns false with `problem` set for a payload
  /// whose length does not match its measurement count, or an epoch without a GPS week.
  /// Measurements of unknown systems, satellites or signals are dropped and counted.
  bool decode(const std::vector<std::uint8_t>& payload, ObservationEpoch& epoch, std::string& problem);

  /// GLONASS frequency channels seen (slot -> k), for the RINEX header.
  const std::map<int, int>& glonassChannels() const { return glonassChannels_; }
  std::size_t droppedMeasurements() const { return dropped_; }
  /// Values left out because RINEX cannot hold them (not finite, or |v| >= 1e9).
  std::size_t droppedValues() const { return droppedValues_; }

 private:
  struct LockState {
    double lockSeconds = 0.0;
    bool halfCycleSubtracted = false;
    bool slipPending = false;  // a slip not yet reported on a valid carrier
  };
  std::map<std::pair<SatId, std::string>, LockState> locks_;
  std::map<int, int> glonassChannels_;
  std::size_t dropped_ = 0;
  std::size_t droppedValues_ = 0;
};

}  // namespace slipguard::gnss
