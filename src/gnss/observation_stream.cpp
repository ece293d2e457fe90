#include "slipguard/gnss/observation_stream.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_obs_codes.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rtcm3_reader.h"
#include "slipguard/gnss/ubx_reader.h"
#include "slipguard/io/stop_signal.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace slipguard::gnss {
namespace {

using Clock = ObservationSource::Clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::min(s, 1e6)));
}

// Bytes enough to tell RTCM 3 from UBX: both frame types with a good CRC / checksum are rare
// in noise; past this many bytes without one the stream is neither.
constexpr std::size_t kDetectBytes = 64 * 1024;

}  // namespace

ObservationStream::ObservationStream(const io::StreamUri& uri, const ObservationStreamOptions& options,
                                     WarningLog& warnings)
    : uri_(uri), options_(options), warnings_(warnings), name_(uri.text) {
  if (!options_.format.empty() && options_.format != "rtcm3" && options_.format != "ubx")
    throw Error("a stream's format is rtcm3 or ubx (RINEX is read from files), not '" + options_.format + "'", name_);
  source_ = std::make_unique<io::ReconnectingSource>(uri_, options_.bytes, options_.reconnect);
  source_->onEvent([this](const std::string& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    events_.push_back(e);
  });
  thread_ = std::thread([this] { pump(); });
}

const ObservationHeader& ObservationStream::header() const {
  if (!headerReady_) const_cast<ObservationStream*>(this)->waitForHeader();
  return header_;
}

ObservationStream::~ObservationStream() { stop(); }

void ObservationStream::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

// The byte thread: reads, queues, and says when the stream ended or was refused for good.
void ObservationStream::pump() {
  std::size_t connections = 0;
  while (!stop_) {
    Chunk chunk;
    io::ByteSource::Status s;
    try {
      s = source_->read(chunk.bytes, 64 * 1024, 0.1);
    } catch (const Error& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      fatal_ = e.message();
      ended_ = true;
      arrived_.notify_all();
      return;
    }
    connections_ = source_->connections();
    losses_ = source_->losses();
    if (s == io::ByteSource::Status::Data) {
      chunk.at = Clock::now();
      chunk.reconnected = connections > 0 && connections_ > connections;
      connections = connections_;
      std::lock_guard<std::mutex> lock(mutex_);
      chunks_.push_back(std::move(chunk));
      arrived_.notify_all();
    } else if (s == io::ByteSource::Status::Closed) {
      std::lock_guard<std::mutex> lock(mutex_);
      ended_ = true;
      arrived_.notify_all();
      return;
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ended_ = true;
  arrived_.notify_all();
}

void ObservationStream::newDecoder() {
  const GpsTime approximate = lastTime_.value_or(options_.approximate);
  if (format_ == "rtcm3") {
    rtcm_ = std::make_unique<Rtcm3Decoder>(name_, approximate, &warnings_);
    rtcm_->completeOnLastMessage(true);
  } else {
    ubx_ = std::make_unique<UbxDecoder>(name_, &warnings_);
  }
  navTaken_ = 0;
}

// The stream's end or a lost connection: the decoder's last epoch completed, a cut frame counted.
void ObservationStream::finishDecoder() {
  if (rtcm_) {
    rtcm_->finish();
    takeDecoded(lastArrival_.value_or(Clock::now()));
    previousFrames_ += rtcm_->log().stream.frames;
    previousBad_ += rtcm_->log().stream.badCrcs;
    rtcm_.reset();
  }
  if (ubx_) {
    ubx_->finish();
    takeDecoded(lastArrival_.value_or(Clock::now()));
    previousFrames_ += ubx_->log().stream.frames;
    previousBad_ += ubx_->log().stream.badChecksums;
    ubx_.reset();
  }
}

void ObservationStream::takeDecoded(Clock::time_point at) {
  std::vector<ObservationEpoch> epochs;
  const std::vector<KeplerEphemeris>* kepler = nullptr;
  if (rtcm_) {
    epochs = rtcm_->takeEpochs();
    kepler = &rtcm_->log().nav.kepler;
    stats_.frames = previousFrames_ + rtcm_->log().stream.frames;
    stats_.badFrames = previousBad_ + rtcm_->log().stream.badCrcs;
  } else if (ubx_) {
    epochs = ubx_->takeEpochs();
    kepler = &ubx_->log().nav.kepler;
    stats_.frames = previousFrames_ + ubx_->log().stream.frames;
    stats_.badFrames = previousBad_ + ubx_->log().stream.badChecksums;
  }
  if (kepler)
    for (; navTaken_ < kepler->size(); ++navTaken_) nav_.kepler.push_back((*kepler)[navTaken_]);
  for (auto& e : epochs) {
    // After a reconnection the decoder starts afresh: an epoch it saw before the loss is not repeated.
    if (lastTime_ && !(e.time > *lastTime_)) continue;
    lastTime_ = e.time;
    epochs_.emplace_back(std::move(e), at);
  }
}

void ObservationStream::detectFormat() {
  if (!options_.format.empty()) {
    format_ = options_.format;
    return;
  }
  const std::string head(undetected_.begin(), undetected_.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(undetected_.size(), 200)));
  if (head.find("RINEX VERSION") != std::string::npos)
    throw Error("the stream holds RINEX text: RINEX is read from files (a path), streams carry rtcm3 or ubx", name_);
  Rtcm3Decoder rtcm(name_, options_.approximate);
  rtcm.feed(undetected_.data(), undetected_.size());
  UbxDecoder ubx(name_);
  ubx.feed(undetected_.data(), undetected_.size());
  const auto r = rtcm.log().stream.frames, u = ubx.log().stream.frames;
  if (r > 0 || u > 0) format_ = r >= u ? "rtcm3" : "ubx";
  else if (undetected_.size() >= kDetectBytes)
    throw Error("cannot tell the format of the stream: no RTCM 3 frame with a good CRC and no UBX frame with a good "
                "checksum in its first " + std::to_string(undetected_.size()) + " bytes (give rover_format / base_format)",
                name_);
}

void ObservationStream::decodeQueued() {
  std::deque<Chunk> chunks;
  std::vector<std::string> events;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    chunks.swap(chunks_);
    events.swap(events_);
  }
  for (const auto& e : events) warnings_.warn(kWarnStreamConnection, e, name_);
  for (auto& c : chunks) {
    stats_.bytes += c.bytes.size();
    if (c.reconnected) finishDecoder();  // a frame cut by the loss is not glued to the new bytes
    lastArrival_ = c.at;
    if (format_.empty()) {
      undetected_.insert(undetected_.end(), c.bytes.begin(), c.bytes.end());
      detectFormat();
      if (format_.empty()) continue;
      c.bytes.swap(undetected_);
      undetected_.clear();
    }
    if (!rtcm_ && !ubx_) newDecoder();
    if (rtcm_) rtcm_->feed(c.bytes.data(), c.bytes.size());
    else ubx_->feed(c.bytes.data(), c.bytes.size());
    takeDecoded(c.at);
  }
}

void ObservationStream::waitForHeader() {
  const auto deadline = Clock::now() + seconds(options_.headerTimeoutS);
  const auto position = [this]() -> const std::optional<Rtcm3BasePosition>* {
    return rtcm_ ? &rtcm_->log().basePosition : nullptr;
  };
  std::optional<Rtcm3BasePosition> base;
  for (;;) {
    decodeQueued();
    if (const auto* p = position(); p && *p) base = **p;
    const bool ready = epochs_.size() >= 2 && (!options_.needPosition || base);
    std::unique_lock<std::mutex> lock(mutex_);
    if (fatal_) throw Error(*fatal_, name_);
    if (ready || (ended_ && chunks_.empty()) || Clock::now() > deadline || io::stopRequested()) break;
    arrived_.wait_until(lock, std::min(deadline, Clock::now() + seconds(0.1)));
  }
  bool ended;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ended = ended_ && chunks_.empty();
  }
  if (ended) finishDecoder();
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.0f s", options_.headerTimeoutS);
  if (epochs_.empty())
    throw Error(std::string(ended ? "the stream ended before its first observation epoch"
                                  : std::string("no observation epoch came within ") + seconds) +
                    (format_.empty() ? "" : " (format " + format_ + ")"),
                name_);
  if (options_.needPosition && !base)
    throw Error(std::string("no base position (RTCM 1005 / 1006) came ") + (ended ? "before the stream ended" : std::string("within ") + seconds) +
                    ": give base_position_ecef or base_position_llh in the config",
                name_);
  std::vector<ObservationEpoch> first;
  for (const auto& [e, at] : epochs_) first.push_back(e);
  setObservedTypes(header_, first);
  header_.markerName = uri_.kind == io::StreamUri::Kind::Ntrip ? uri_.mount : "";
  if (first.size() >= 2) header_.interval = std::round((first[1].time - first[0].time) * 1e3) / 1e3;
  if (base) {
    header_.approxPosition = base->ecef;
    header_.antennaDeltaHen.x() = base->antennaHeight;
  }
  stats_.format = format_;
  lastEpochAt_ = Clock::now();
  headerReady_ = true;
}

ObservationSource::Fetch ObservationStream::fetch(ObservationEpoch& epoch, double waitS) {
  header();
  const auto deadline = Clock::now() + seconds(waitS);
  for (;;) {
    decodeQueued();
    if (!epochs_.empty()) {
      auto& [e, at] = epochs_.front();
      lastArrival_ = at;
      if (stats_.epochs > 0 && header_.interval > 0 && lastDelivered_ &&
          e.time - *lastDelivered_ > 1.5 * header_.interval) {
        const double gap = e.time - *lastDelivered_;
        ++stats_.gaps;
        stats_.longestGapS = std::max(stats_.longestGapS, gap);
        char text[160];
        std::snprintf(text, sizeof text, "no epochs from %s to %s (%.1f s): a data gap (arcs break as after an outage)",
                      lastDelivered_->toCalendarString(1).c_str(), e.time.toCalendarString(1).c_str(), gap);
        warnings_.warn(kWarnStreamGap, text, name_);
      }
      lastDelivered_ = e.time;
      epoch = std::move(e);
      epochs_.pop_front();
      ++stats_.epochs;
      lastEpochAt_ = Clock::now();
      return Fetch::Epoch;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    if (ended_ && chunks_.empty()) {
      lock.unlock();
      if (rtcm_ || ubx_) {
        finishDecoder();
        continue;
      }
      if (fatal_) throw Error(*fatal_, name_);
      return Fetch::End;
    }
    const auto now = Clock::now();
    if (io::stopRequested() ||
        (uri_.live() && options_.endAfterIdleS > 0 && now - lastEpochAt_ > seconds(options_.endAfterIdleS))) {
      lock.unlock();
      stop();
      continue;
    }
    if (now >= deadline) return Fetch::NotYet;
    arrived_.wait_until(lock, std::min(deadline, now + seconds(0.1)));
  }
}

const NavigationData& ObservationStream::navigation() const { return nav_; }

ObservationStreamStats ObservationStream::stats() const {
  ObservationStreamStats s = stats_;
  s.connections = connections_;
  s.losses = losses_;
  return s;
}

std::unique_ptr<ObservationSource> openObservationSource(const std::vector<std::string>& inputs,
                                                         const ObservationStreamOptions& options, WarningLog& warnings) {
  if (inputs.empty()) throw Error("no observation input given");
  const bool uri = inputs.size() == 1 && io::isStreamUri(inputs.front());
  const io::StreamUri where = uri ? io::parseStreamUri(inputs.front()) : io::StreamUri{};
  bool stream = options.format == "rtcm3" || options.format == "ubx" || (uri && where.live());
  if (options.format == "rinex" && uri && where.live())
    throw Error("RINEX is read from files; a live stream carries rtcm3 or ubx", where.text);
  const std::string path = uri ? where.path : inputs.front();
  if (!stream && options.format.empty() && inputs.size() == 1) {
    // A recorded stream in a file: told by its first bytes (RINEX, plain or compressed, is text
    // or a gzip / compress magic).
    std::ifstream in(path, std::ios::binary);
    unsigned char magic[2] = {0, 0};
    in.read(reinterpret_cast<char*>(magic), 2);
    stream = magic[0] == 0xD3 || (magic[0] == 0xB5 && magic[1] == 0x62);
  }
  if (!stream) {
    if (uri) return std::make_unique<RinexObsReader>(std::vector<std::string>{path}, &warnings);
    return std::make_unique<RinexObsReader>(inputs, &warnings);
  }
  if (inputs.size() > 1) throw Error("a list of inputs is read as RINEX; an RTCM 3 / UBX input is one file or stream", inputs.front());
  io::StreamUri s = uri ? where : io::parseStreamUri(path);
  return std::make_unique<ObservationStream>(s, options, warnings);
}

}  // namespace slipguard::gnss
