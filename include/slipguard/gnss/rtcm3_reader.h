#pragma once
// An RTCM 3 stream or file to observation epochs and the base position: MSM4-7 of GPS, GLONASS,
// Galileo, QZSS and BeiDou (rtcm3_msm.h) and 1005 / 1006 (RTCM 10403.3 section 3.5.3: station
// ARP in ECEF, DF025-DF027, and 1006's antenna height DF028) and ephemerides 1019 (GPS), 1020
// (GLONASS, whose frequency channel also serves later GLONASS MSM), 1042 (BeiDou), 1044 (QZSS),
// 1045 / 1046 (Galileo F/NAV, I/NAV) (rtcm3_ephemeris.h), and the antenna / receiver descriptors
// 1007 / 1008 / 1033 (rtcm3_antenna.h; the antenna and receiver types into the header's
// antennaType / receiverType, which ANT # / TYPE and the ANTEX lookup read). Epochs are assembled from the
// MSM of one epoch time: messages with the same time are merged (the multiple message bit DF393
// says more of the epoch follow), an epoch is complete when a message of a later time arrives or
// the stream ends. Frames failing the CRC are counted and skipped (rtcm3_frame.h); a malformed
// message is skipped with a counted warning (category "rtcm3") naming its byte offset; message
// types not decoded are counted. Fed bytes in chunks, so any transport can drive it.
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rtcm3_antenna.h"
#include "slipguard/gnss/rtcm3_frame.h"
#include "slipguard/gnss/rtcm3_msm.h"
#include "slipguard/gnss/types.h"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace slipguard::gnss {

/// 1005 / 1006: the reference station's antenna reference point.
struct Rtcm3BasePosition {
  int station = 0;                                     // DF003
  Eigen::Vector3d ecef = Eigen::Vector3d::Zero();      // DF025-DF027, m
  double antennaHeight = 0.0;                          // DF028 (1006 only), m
  bool fromMessage1006 = false;
};

struct Rtcm3MessageCounts {
  std::size_t msm = 0;            // MSM4-7 messages decoded
  std::size_t basePositions = 0;  // 1005 / 1006
  std::size_t antennaDescriptors = 0;  // 1007 / 1008 / 1033
  std::size_t ephemerides = 0;    // 1019 / 1020 / 1042 / 1044 / 1045 / 1046 decoded (repeats included)
  std::size_t repeatedEphemerides = 0;  // of those, byte for byte the same message as one kept
                                        // (1020: but for its frame time tk)
  std::size_t malformed = 0;      // messages skipped for a bad length or content
  std::size_t outOfOrder = 0;     // MSM of an epoch before the current one, skipped
  std::size_t incompleteEpochs = 0;  // epochs ended while their last message said more follow
  std::map<int, std::size_t> other;  // message number -> count, of those not decoded
  std::size_t unmappedSignals = 0;   // MSM signal IDs with no RINEX code slipguard maps
  std::size_t droppedWithoutChannel = 0;  // GLONASS carriers / Dopplers without a channel
};

struct Rtcm3Log {
  ObservationHeader header;  // codes seen per system, GLONASS channels, first epoch, base position, antenna
  std::vector<ObservationEpoch> epochs;
  std::optional<Rtcm3BasePosition> basePosition;  // the latest 1005 / 1006
  std::optional<Rtcm3AntennaDescriptor> antenna;  // 1007 / 1008 / 1033, the latest of each field
  NavigationData nav;  // the ephemerides (Kepler and GLONASS), each distinct message once, in order of arrival
  Rtcm3StreamStats stream;
  Rtcm3MessageCounts counts;
};

class Rtcm3Decoder {
 public:
  /// `approximate` (GPST) resolves the week of the MSM times, which carry only the time of week;
  /// after the first epoch the latest epoch is used. `name` is used in warnings.
  Rtcm3Decoder(std::string name, const GpsTime& approximate, WarningLog* warnings = nullptr);
  Rtcm3Decoder(const Rtcm3Decoder&) = delete;
  Rtcm3Decoder& operator=(const Rtcm3Decoder&) = delete;

  void feed(const std::uint8_t* data, std::size_t size);
  /// Ends the stream: the last epoch is completed, a truncated last frame counted; fills the header.
  void finish();
  const Rtcm3Log& log() const { return log_; }
  Rtcm3Log takeLog() { return std::move(log_); }
  /// Streaming (gnss/observation_stream.h): the epochs completed since the last call, oldest
  /// first, so memory stays bounded; with `eager`, an epoch is complete at its message whose
  /// multiple message bit is clear, not only when the next epoch's first message arrives.
  std::vector<ObservationEpoch> takeEpochs();
  void completeOnLastMessage(bool eager) { eager_ = eager; }

 private:
  void onFrame(const Rtcm3Frame& frame);
  void addMsm(const Rtcm3MsmMessage& message, std::uint64_t offset);
  void completeEpoch();
  bool decodeBasePosition(const Rtcm3Frame& frame);
  void addEphemeris(const Rtcm3Frame& frame);
  void addGlonassEphemeris(const Rtcm3Frame& frame);
  void warn(std::uint64_t offset, const std::string& message);

  std::string name_;
  GpsTime approximate_;
  WarningLog* warnings_;
  Rtcm3FrameSplitter splitter_;
  Rtcm3MsmDecoder msm_;
  std::optional<ObservationEpoch> pending_;
  bool pendingMoreFollow_ = false;
  bool eager_ = false;
  bool lastHandedOver_ = false;  // log_.epochs holds only the last epoch, already taken
  Rtcm3Log log_;
  std::set<std::vector<std::uint8_t>> seenEphemerides_;  // payloads kept, to skip the broadcast's repeats
};

/// Reads a whole RTCM 3 file. Throws slipguard::Error naming the file when it cannot be opened,
/// is empty, or holds no frame with a good CRC.
Rtcm3Log readRtcm3File(const std::string& path, const GpsTime& approximate, WarningLog* warnings = nullptr);
/// The same from bytes in memory (`name` in messages); for tests and the fuzzer.
Rtcm3Log decodeRtcm3Bytes(const std::vector<std::uint8_t>& bytes, const std::string& name, const GpsTime& approximate,
                          WarningLog* warnings = nullptr);

}  // namespace slipguard::gnss
