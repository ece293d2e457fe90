#pragma once
// A u-blox UBX log or stream to observation epochs and broadcast ephemerides: RXM-RAWX
// (ubx_raw_measurements.h) and RXM-SFRBX (class 0x02, id 0x13; Interface Description 3.15.4)
// for GPS L1 C/A LNAV (gps_lnav.h) and Galileo E1-B I/NAV (galileo_inav.h). Navigation data of
// the other systems and signals (GLONASS, BeiDou, QZSS, SBAS, GPS CNAV, Galileo E5b I/NAV) are
// counted and skipped: take them from RTCM or a RINEX navigation file. Bytes that fail the
// checksum are counted and skipped (ubx_frame.h); a malformed message is skipped with a counted
// warning (category "ubx") naming its byte offset. The decoder is fed bytes in chunks, so any transport can drive it.
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/galileo_inav.h"
#include "slipguard/gnss/gps_lnav.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/ubx_frame.h"
#include "slipguard/gnss/ubx_raw_measurements.h"

#include <string>
#include <vector>

namespace slipguard::gnss {

/// Messages decoded, by kind.
struct UbxMessageCounts {
  std::size_t rawx = 0;               // RXM-RAWX epochs kept
  std::size_t sfrbx = 0;              // RXM-SFRBX messages read
  std::size_t sfrbxSkipped = 0;       // of those, systems/signals not decoded (GLONASS, BeiDou, CNAV ...)
  std::size_t navRejected = 0;        // of those, LNAV subframes / I/NAV pages failing their checks
  std::size_t malformed = 0;          // messages skipped for a bad length or content
  std::size_t other = 0;              // other messages (NAV-PVT, MON-..., ACK-...), ignored
  std::size_t unmappedMeasurements = 0;  // RXM-RAWX measurements of unknown systems or signals
  std::size_t droppedValues = 0;         // values RINEX cannot hold (not finite, |v| >= 1e9)
};

/// Everything decoded from a UBX log.
struct UbxLog {
  ObservationHeader header;  // types seen per system, GLONASS channels, first epoch
  std::vector<ObservationEpoch> epochs;
  NavigationData nav;        // GPS LNAV and Galileo I/NAV ephemerides, in order of completion
  UbxStreamStats stream;
  UbxMessageCounts counts;
};

class UbxDecoder {
 public:
  /// `name` (a file name) is used in warnings; warnings may be null.
  explicit UbxDecoder(std::string name, WarningLog* warnings = nullptr);
  UbxDecoder(const UbxDecoder&) = delete;
  UbxDecoder& operator=(const UbxDecoder&) = delete;

  void feed(const std::uint8_t* data, std::size_t size);
  /// Ends the stream: a truncated last frame is counted as skipped bytes with a warning; fills
  /// the header's observation types from the epochs decoded.
  void finish();
  const UbxLog& log() const { return log_; }
  UbxLog takeLog() { return std::move(log_); }
  /// Streaming (gnss/observation_stream.h): the epochs decoded since the last call, oldest first.
  std::vector<ObservationEpoch> takeEpochs();

 private:
  void onFrame(const UbxFrame& frame);
  void decodeSfrbx(const UbxFrame& frame);
  void warn(std::uint64_t offset, const std::string& message);

  std::string name_;
  WarningLog* warnings_;
  UbxFrameSplitter splitter_;
  UbxRawxDecoder rawx_;
  GpsLnavDecoder lnav_;
  GalileoInavDecoder inav_;
  UbxLog log_;
  bool lastHandedOver_ = false;  // log_.epochs holds only the last epoch, already taken
};

/// Reads a whole UBX file. Throws slipguard::Error naming the file when it cannot be opened,
/// is empty, or holds no UBX frame with a good checksum.
UbxLog readUbxFile(const std::string& path, WarningLog* warnings = nullptr);
/// The same from bytes in memory (`name` in messages); for tests and the fuzzer.
UbxLog decodeUbxBytes(const std::vector<std::uint8_t>& bytes, const std::string& name,
                      WarningLog* warnings = nullptr);

}  // namespace slipguard::gnss
