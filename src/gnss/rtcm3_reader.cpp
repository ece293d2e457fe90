#include "slipguard/gnss/rtcm3_reader.h"

#include "decoded_epochs.h"
#include "rtcm3_bits.h"
#include "slipguard/gnss/rtcm3_ephemeris.h"
#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_obs_codes.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <tuple>

namespace slipguard::gnss {
namespace {

constexpr char kCategory[] = "rtcm3";


}  // namespace

Rtcm3Decoder::Rtcm3Decoder(std::string name, const GpsTime& approximate, WarningLog* warnings)
    : name_(std::move(name)),
      approximate_(approximate),
      warnings_(warnings),
      splitter_([this](const Rtcm3Frame& f) { onFrame(f); },
                [this](std::uint64_t offset) { warn(offset, "RTCM 3 CRC error; frame skipped"); }) {}

void Rtcm3Decoder::warn(std::uint64_t offset, const std::string& message) {
  if (warnings_) warnings_->warn(kCategory, "byte " + std::to_string(offset) + ": " + message, name_);
}

void Rtcm3Decoder::feed(const std::uint8_t* data, std::size_t size) {
  splitter_.feed(data, size);
  log_.stream = splitter_.stats();
}

void Rtcm3Decoder::onFrame(const Rtcm3Frame& frame) {
  GnssSystem system;
  int type = 0;
  if (rtcm3MsmType(frame.messageNumber, system, type)) {
    Rtcm3MsmMessage message;
    std::string problem;
    if (!msm_.decode(frame.payload, approximate_, message, problem)) {
      ++log_.counts.malformed;
      warn(frame.offset, problem + "; skipped");
      return;
    }
    ++log_.counts.msm;
    addMsm(message, frame.offset);
  } else if (frame.messageNumber == 1005 || frame.messageNumber == 1006) {
    if (!decodeBasePosition(frame)) {
      ++log_.counts.malformed;
      warn(frame.offset, "message " + std::to_string(frame.messageNumber) + " of " +
                             std::to_string(frame.payload.size()) + " bytes is too short; skipped");
      return;
    }
    ++log_.counts.basePositions;
  } else if (isRtcm3KeplerEphemeris(frame.messageNumber)) {
    addEphemeris(frame);
  } else if (frame.messageNumber == 1020) {
    addGlonassEphemeris(frame);
  } else if (frame.messageNumber == 1007 || frame.messageNumber == 1008 || frame.messageNumber == 1033) {
    Rtcm3AntennaDescriptor descriptor = log_.antenna.value_or(Rtcm3AntennaDescriptor{});
    std::string problem;
    if (!decodeRtcm3AntennaDescriptor(frame.payload, descriptor, problem)) {
      ++log_.counts.malformed;
      warn(frame.offset, problem + "; skipped");
      return;
    }
    ++log_.counts.antennaDescriptors;
    log_.antenna = descriptor;
  } else {
    ++log_.counts.other[frame.messageNumber];
  }
}

void Rtcm3Decoder::addEphemeris(const Rtcm3Frame& frame) {
  KeplerEphemeris eph;
  std::string problem;
  const GpsTime now = pending_ ? pending_->time : approximate_;
  if (!decodeRtcm3KeplerEphemeris(frame.payload, now, eph, problem)) {
    ++log_.counts.malformed;
    warn(frame.offset, problem + "; skipped");
    return;
  }
  ++log_.counts.ephemerides;
  if (!seenEphemerides_.insert(frame.payload).second) {
    ++log_.counts.repeatedEphemerides;
    return;
  }
  log_.nav.kepler.push_back(eph);
}

void Rtcm3Decoder::addGlonassEphemeris(const Rtcm3Frame& frame) {
  GlonassEphemeris eph;
  std::string problem;
  if (!decodeRtcm3GlonassEphemeris(frame.payload, pending_ ? pending_->time : approximate_, eph, problem)) {
    ++log_.counts.malformed;
    warn(frame.offset, problem + "; skipped");
    return;
  }
  ++log_.counts.ephemerides;
  // The channel is what MSM4/6 GLONASS carriers need (they carry none).
  msm_.setGlonassChannel(eph.sat.prn, eph.frequencyChannel);
  // A repeat: the same message but for tk (DF107, bits 27-38), which advances every 30 s frame.
  std::vector<std::uint8_t> key = frame.payload;
  for (int bit = 27; bit < 39; ++bit) key[bit / 8] &= static_cast<std::uint8_t>(~(0x80u >> (bit % 8)));
  if (!seenEphemerides_.insert(key).second) {
    ++log_.counts.repeatedEphemerides;
    return;
  }
  log_.nav.glonass.push_back(eph);
}

void Rtcm3Decoder::addMsm(const Rtcm3MsmMessage& message, std::uint64_t offset) {
  if (pending_ && std::abs(message.time - pending_->time) > 1e-4) {
    if (message.time < pending_->time) {
      ++log_.counts.outOfOrder;
      warn(offset, "MSM epoch " + message.time.toCalendarString(3) + " before the current epoch " +
                       pending_->time.toCalendarString(3) + "; skipped");
      return;
    }
    completeEpoch();
  }
  if (!pending_) {
    if (!log_.epochs.empty() && !(message.time > log_.epochs.back().time)) {
      ++log_.counts.outOfOrder;
      warn(offset, "MSM epoch " + message.time.toCalendarString(3) + " not after the previous epoch; skipped");
      return;
    }
    pending_ = ObservationEpoch{};
    pending_->time = message.time;
  }
  for (const auto& s : message.satellites) {
    auto it = std::find_if(pending_->satellites.begin(), pending_->satellites.end(),
                           [&](const SatelliteObservation& o) { return o.sat == s.sat; });
    if (it == pending_->satellites.end()) pending_->satellites.push_back(s);
    else
      for (const auto& [code, v] : s.values) it->values[code] = v;
  }
  pendingMoreFollow_ = message.moreFollow;
  if (eager_ && !pendingMoreFollow_) completeEpoch();
}

void Rtcm3Decoder::completeEpoch() {
  if (!pending_) return;
  if (pendingMoreFollow_) {
    ++log_.counts.incompleteEpochs;
    warn(splitter_.pendingOffset(), "epoch " + pending_->time.toCalendarString(3) +
                                        " ended while its last MSM said more follow (messages lost?)");
  }
  std::sort(pending_->satellites.begin(), pending_->satellites.end(),
            [](const SatelliteObservation& a, const SatelliteObservation& b) { return a.sat < b.sat; });
  approximate_ = pending_->time;
  log_.epochs.push_back(std::move(*pending_));
  pending_.reset();
  pendingMoreFollow_ = false;
}

// 1005 (table 3.5-5): DF002, DF003, DF021 ITRF year, DF022-DF024 systems, DF141 reference
// station, DF025 X (38 bits, 0.0001 m), DF142, DF001, DF026 Y, DF364 quarter cycle, DF027 Z;
// 1006 adds DF028 antenna height (16 bits, 0.0001 m).
bool Rtcm3Decoder::decodeBasePosition(const Rtcm3Frame& frame) {
  detail::BitReader r(frame.payload);
  Rtcm3BasePosition base;
  r.skip(12);
  base.station = static_cast<int>(r.u(12));
  r.skip(6 + 1 + 1 + 1 + 1);
  base.ecef.x() = r.s(38) * 1e-4;
  r.skip(1 + 1);
  base.ecef.y() = r.s(38) * 1e-4;
  r.skip(2);
  base.ecef.z() = r.s(38) * 1e-4;
  if (frame.messageNumber == 1006) {
    base.antennaHeight = r.u(16) * 1e-4;
    base.fromMessage1006 = true;
  }
  if (r.overrun()) return false;
  log_.basePosition = base;
  return true;
}

void Rtcm3Decoder::finish() {
  if (const std::size_t n = splitter_.pending())
    warn(splitter_.pendingOffset(), "truncated RTCM 3 frame at the end (" + std::to_string(n) + " bytes); skipped");
  splitter_.finish();
  pendingMoreFollow_ = false;  // the stream's end completes the last epoch
  completeEpoch();
  log_.stream = splitter_.stats();
  log_.counts.unmappedSignals = msm_.unmappedSignals();
  log_.counts.droppedWithoutChannel = msm_.droppedWithoutChannel();
  if (log_.counts.droppedWithoutChannel > 0 && warnings_)
    warnings_->warn(kCategory, std::to_string(log_.counts.droppedWithoutChannel) +
                                   " GLONASS carriers / Dopplers without a frequency channel; left out",
                    name_);
  setObservedTypes(log_.header, log_.epochs);
  log_.header.glonassChannels = msm_.glonassChannels();
  if (log_.basePosition) {
    log_.header.approxPosition = log_.basePosition->ecef;
    log_.header.antennaDeltaHen.x() = log_.basePosition->antennaHeight;
  }
  if (log_.antenna) {
    log_.header.antennaType = log_.antenna->antenna;
    if (log_.antenna->hasReceiver) log_.header.receiverType = log_.antenna->receiverType;
  }
}

std::vector<ObservationEpoch> Rtcm3Decoder::takeEpochs() { return detail::takeDecodedEpochs(log_.epochs, lastHandedOver_); }

Rtcm3Log decodeRtcm3Bytes(const std::vector<std::uint8_t>& bytes, const std::string& name, const GpsTime& approximate,
                          WarningLog* warnings) {
  if (bytes.empty()) throw Error("empty RTCM 3 file", name);
  Rtcm3Decoder decoder(name, approximate, warnings);
  decoder.feed(bytes.data(), bytes.size());
  decoder.finish();
  if (decoder.log().stream.frames == 0)
    throw Error("no RTCM 3 frame with a valid CRC in " + std::to_string(bytes.size()) + " bytes", name);
  return decoder.takeLog();
}

Rtcm3Log readRtcm3File(const std::string& path, const GpsTime& approximate, WarningLog* warnings) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open RTCM 3 file", path);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error("read error", path);
  return decodeRtcm3Bytes(bytes, path, approximate, warnings);
}

}  // namespace slipguard::gnss
