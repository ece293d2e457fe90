#pragma once
// RTCM 3 Multiple Signal Messages, MSM4 to MSM7 (RTCM 10403.3 section 3.5.16, tables 3.5-78 to
// 3.5-91) of GPS 1074-1077, GLONASS 1084-1087, Galileo 1094-1097, QZSS 1114-1117 and BeiDou
// 1124-1127, into observations with RINEX 3 codes:
//   - pseudorange (m) = (DF397 + DF398 / 1024 + fine DF400 / DF405) ms * c;
//   - carrier (cycles) = (DF397 + DF398 / 1024 + fine DF401 / DF406) ms * c / wavelength;
//   - Doppler (Hz) = -(DF399 + DF404 * 0.0001) m/s / wavelength (MSM5 and MSM7 only);
//   - C/N0 from DF403 (1 dB-Hz) or DF408 (1/16 dB-Hz);
//   - LLI bit 0 (possible slip) when a signal is first seen, or its lock-time indicator (DF402 /
//     DF407, as the minimum lock time it stands for) is 0 or below the previous message's; a
//     slip seen while the carrier is missing is reported on the next carrier (as ubx_raw_measurements.h);
//     LLI bit 1 (half-cycle ambiguity) from DF420.
// GLONASS carriers and Dopplers need the frequency channel: from MSM5/7's extended satellite
// information (channel + 7), else from an earlier message or 1020; without one they are dropped
// and counted. Epoch time: GPS, Galileo, QZSS time of week DF004 / DF248 / DF428 (ms); BeiDou
// DF427 in BDT (GPST - 14 s); GLONASS DF416 day of week and DF034 time of day in GLONASS time
// (UTC + 3 h), to GPST with the leap seconds of core/time. The week (and for GLONASS an unknown
// day, DF416 = 7) is taken nearest to an approximate time the caller gives.
#include "slipguard/gnss/types.h"

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace slipguard::gnss {

/// The system and MSM type (4..7) of a message number; false for a number that is not MSM4-7
/// of GPS, GLONASS, Galileo, QZSS or BeiDou.
bool rtcm3MsmType(int messageNumber, GnssSystem& system, int& msmType);
/// The RINEX 3 code suffix ("1C", "2L", "7Q") of MSM signal ID 1..32 (RTCM 10403.3 tables
/// 3.5-91 to 3.5-108), or "" where slipguard maps none.
std::string rtcm3MsmSignalCode(GnssSystem system, int signalId);
/// The signal ID of a code suffix (the inverse), 0 if none.
int rtcm3MsmSignalId(GnssSystem system, const std::string& suffix);
/// Minimum lock time in ms of a lock-time indicator: DF402 (4 bits, MSM4/5) or DF407 (10 bits,
/// MSM6/7, "extended resolution"); -1 for the reserved values of DF407.
long long rtcm3LockTimeMs(int indicator, bool extended);

/// One decoded MSM.
struct Rtcm3MsmMessage {
  GnssSystem system = GnssSystem::Gps;
  int msmType = 0;
  int station = 0;                 // DF003
  GpsTime time;                    // epoch in GPST
  bool moreFollow = false;         // DF393 multiple message bit: more MSM of this epoch follow
  std::vector<SatelliteObservation> satellites;
};

class Rtcm3MsmDecoder {
 public:
  /// Decodes one MSM payload; `approximate` resolves the week (and an unknown GLONASS day).
  /// Returns false with `problem` set for a payload too short for its masks or the wrong
  /// system or type.
  bool decode(const std::vector<std::uint8_t>& payload, const GpsTime& approximate, Rtcm3MsmMessage& out,
              std::string& problem);

  /// GLONASS frequency channels known (slot -> k), from MSM5/7 or setGlonassChannel().
  const std::map<int, int>& glonassChannels() const { return glonassChannels_; }
  void setGlonassChannel(int slot, int channel) { glonassChannels_[slot] = channel; }
  /// Signals with an ID slipguard maps to no RINEX code, dropped.
  std::size_t unmappedSignals() const { return unmapped_; }
  /// GLONASS carriers / Dopplers dropped for want of a frequency channel.
  std::size_t droppedWithoutChannel() const { return noChannel_; }

 private:
  struct LockState {
    long long lockMs = 0;
    bool slipPending = false;  // a slip not yet reported on a valid carrier
  };
  std::map<std::pair<SatId, std::string>, LockState> locks_;
  std::map<int, int> glonassChannels_;
  std::size_t unmapped_ = 0;
  std::size_t noChannel_ = 0;
};

/// The GPST of an MSM epoch time field (30 bits, as above) of `system`, nearest `approximate`.
GpsTime rtcm3MsmEpochTime(GnssSystem system, std::uint32_t field, const GpsTime& approximate);

}  // namespace slipguard::gnss
