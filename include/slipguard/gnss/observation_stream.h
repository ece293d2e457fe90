#pragma once
// Observation epochs from a byte stream (io/stream_uri.h: a file, stdin, TCP, NTRIP, serial) in
// RTCM 3 (rtcm3_reader.h) or u-blox UBX (ubx_reader.h), told by the config or from the first
// bytes. A thread of its own only moves bytes (io/reconnecting_source.h: reconnection with
// back-off); they are decoded on the reader's thread in fetch(), so warnings and decoders need
// no locks. An RTCM epoch is handed over at its last MSM (multiple message bit clear), a UBX
// epoch at its RXM-RAWX: no wait for the next epoch.
// A stream has no header: the constructor waits (at most headerTimeoutS) for its first epochs
// and makes one from them (types seen, the interval of the first two epochs, the latest 1005 /
// 1006 as APPROX POSITION and antenna height where needPosition asks for one).
// A lost connection is a gap in the epochs (counted, warned "stream_gap" with its span when
// the epochs resume), never an error; frames failing their CRC / checksum are counted (the
// decoders' warnings, categories "rtcm3" / "ubx") and skipped.
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/observation_source.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/io/reconnecting_source.h"

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace slipguard::gnss {

class Rtcm3Decoder;
class UbxDecoder;

inline constexpr const char* kWarnStreamGap = "stream_gap";
inline constexpr const char* kWarnStreamConnection = "stream_connection";

struct ObservationStreamOptions {
  std::string format;          // "rtcm3", "ubx", or "" to tell from the bytes
  GpsTime approximate;         // resolves the RTCM week (MSM times carry the time of week only)
  double headerTimeoutS = 30;  // for the first epochs (and the base position)
  bool needPosition = false;   // wait for a 1005 / 1006 too
  double endAfterIdleS = 0;    // a live stream ends after this long without an epoch (0: never)
  io::ByteSourceOptions bytes;
  io::ReconnectOptions reconnect;
};

/// What came through a stream (summary.json "streams").
struct ObservationStreamStats {
  std::string format;
  std::size_t bytes = 0, frames = 0, badFrames = 0, epochs = 0;
  std::size_t connections = 0, losses = 0, gaps = 0;
  double longestGapS = 0;
};

class ObservationStream : public ObservationSource {
 public:
  /// Starts reading. header() and fetch() throw slipguard::Error naming the URI when the stream
  /// cannot be opened for good (a fatal refusal: no mountpoint, wrong password), its format
  /// cannot be told, or no epoch (or no base position) comes within headerTimeoutS.
  /// `warnings` must outlive the stream.
  ObservationStream(const io::StreamUri& uri, const ObservationStreamOptions& options, WarningLog& warnings);
  ~ObservationStream() override;
  ObservationStream(const ObservationStream&) = delete;
  ObservationStream& operator=(const ObservationStream&) = delete;

  /// Waits for the stream's first epochs on the first call (so the streams of a session all
  /// connect before any waits); throws slipguard::Error as the constructor describes.
  const ObservationHeader& header() const override;
  Fetch fetch(ObservationEpoch& epoch, double waitS) override;
  const std::string& name() const override { return name_; }
  /// Live streams only (a file's bytes are all there at once).
  std::optional<Clock::time_point> arrivalOfLast() const override {
    return uri_.live() ? lastArrival_ : std::nullopt;
  }

  /// Broadcast ephemerides decoded so far (RTCM 1019 / 1042, UBX LNAV / I/NAV).
  const NavigationData& navigation() const;
  ObservationStreamStats stats() const;
  /// Ends the byte thread; fetch() then returns what is decoded, then End.
  void stop();

 private:
  struct Chunk {
    std::vector<std::uint8_t> bytes;
    Clock::time_point at;
    bool reconnected = false;  // the first bytes of a new connection
  };
  void pump();
  void decodeQueued();
  void detectFormat();
  void newDecoder();
  void finishDecoder();
  void takeDecoded(Clock::time_point at);
  void waitForHeader();

  io::StreamUri uri_;
  ObservationStreamOptions options_;
  WarningLog& warnings_;
  std::string name_;
  ObservationHeader header_;
  bool headerReady_ = false;

  // Shared with the byte thread.
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<Chunk> chunks_;
  std::vector<std::string> events_;
  std::optional<std::string> fatal_;
  bool ended_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> connections_{0}, losses_{0};
  std::unique_ptr<io::ReconnectingSource> source_;
  std::thread thread_;

  // The reader's side.
  std::string format_;
  std::vector<std::uint8_t> undetected_;
  std::unique_ptr<Rtcm3Decoder> rtcm_;
  std::unique_ptr<UbxDecoder> ubx_;
  NavigationData nav_;
  std::size_t navTaken_ = 0;
  std::deque<std::pair<ObservationEpoch, Clock::time_point>> epochs_;
  std::optional<GpsTime> lastTime_;       // of the last epoch decoded
  std::optional<GpsTime> lastDelivered_;  // of the last epoch fetched
  bool gapOpen_ = false;
  std::optional<Clock::time_point> lastArrival_;
  Clock::time_point lastEpochAt_;
  ObservationStreamStats stats_;
  std::size_t previousFrames_ = 0, previousBad_ = 0;  // of decoders already finished
};

/// The observations of one receiver: RINEX files (a list is one session in pieces:
/// rinex_obs_reader.h) or one RTCM 3 / UBX file or stream URI (options.format, else told by
/// the URI or the file's first bytes). Throws slipguard::Error as the reader chosen does.
std::unique_ptr<ObservationSource> openObservationSource(const std::vector<std::string>& inputs,
                                                         const ObservationStreamOptions& options, WarningLog& warnings);

}  // namespace slipguard::gnss
