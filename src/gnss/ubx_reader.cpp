#include "slipguard/gnss/ubx_reader.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_obs_codes.h"
#include "decoded_epochs.h"
#include "ubx_fields.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <tuple>

namespace slipguard::gnss {
namespace {

constexpr std::uint8_t kClassRxm = 0x02, kIdRawx = 0x15, kIdSfrbx = 0x13;
constexpr char kCategory[] = "ubx";


}  // namespace

UbxDecoder::UbxDecoder(std::string name, WarningLog* warnings)
    : name_(std::move(name)),
      warnings_(warnings),
      splitter_([this](const UbxFrame& f) { onFrame(f); },
                [this](std::uint64_t offset) { warn(offset, "UBX checksum error; frame skipped"); }) {}

void UbxDecoder::warn(std::uint64_t offset, const std::string& message) {
  if (warnings_) warnings_->warn(kCategory, "byte " + std::to_string(offset) + ": " + message, name_);
}

void UbxDecoder::feed(const std::uint8_t* data, std::size_t size) {
  splitter_.feed(data, size);
  log_.stream = splitter_.stats();
}

void UbxDecoder::onFrame(const UbxFrame& frame) {
  if (frame.messageClass == kClassRxm && frame.messageId == kIdRawx) {
    ObservationEpoch epoch;
    std::string problem;
    if (!rawx_.decode(frame.payload, epoch, problem)) {
      ++log_.counts.malformed;
      warn(frame.offset, problem + "; skipped");
      return;
    }
    if (!log_.epochs.empty() && !(epoch.time > log_.epochs.back().time)) {
      ++log_.counts.malformed;
      warn(frame.offset, "RXM-RAWX epoch " + epoch.time.toCalendarString(3) + " not after the previous one; skipped");
      return;
    }
    ++log_.counts.rawx;
    log_.epochs.push_back(std::move(epoch));
  } else if (frame.messageClass == kClassRxm && frame.messageId == kIdSfrbx) {
    ++log_.counts.sfrbx;
    decodeSfrbx(frame);
  } else {
    ++log_.counts.other;
  }
}

std::vector<ObservationEpoch> UbxDecoder::takeEpochs() { return detail::takeDecodedEpochs(log_.epochs, lastHandedOver_); }

// RXM-SFRBX (Interface Description 3.15.4): gnssId, svId, sigId (version 2), freqId,
// numWords, chn, version, reserved, then numWords 32-bit words.
void UbxDecoder::decodeSfrbx(const UbxFrame& frame) {
  const auto& p = frame.payload;
  if (p.size() < 8 || p.size() != 8 + 4 * static_cast<std::size_t>(p[4])) {
    ++log_.counts.malformed;
    warn(frame.offset, "RXM-SFRBX of " + std::to_string(p.size()) + " bytes does not match its word count; skipped");
    return;
  }
  const int gnssId = p[0], svId = p[1], sigId = p[2], numWords = p[4], version = p[6];
  const auto word = [&](int i) { return detail::u4(p.data() + 8 + 4 * i); };
  SatId sat;
  const bool known = ubxSatellite(gnssId, svId, sat);
  // The receiver time (latest epoch) resolves the GPS 10-bit week; without one, wait.
  const bool haveTime = !log_.epochs.empty();
  KeplerEphemeris eph;
  if (known && haveTime && sat.system == GnssSystem::Gps && (version < 2 || sigId == 0) && numWords == 10) {
    std::array<std::uint32_t, 10> words;
    for (int i = 0; i < 10; ++i) words[i] = word(i);
    const auto result = lnav_.addSubframe(sat, words, log_.epochs.back().time, eph);
    if (result == GpsLnavDecoder::Result::NewEphemeris) log_.nav.kepler.push_back(eph);
    if (result == GpsLnavDecoder::Result::Repeated) {
      // The record keeps the transmission time of its latest frame, as convbin writes it.
      for (auto it = log_.nav.kepler.rbegin(); it != log_.nav.kepler.rend(); ++it)
        if (it->sat == eph.sat) {
          it->transmissionTime = eph.transmissionTime;
          break;
        }
    }
    if (result == GpsLnavDecoder::Result::Invalid) ++log_.counts.navRejected;
    return;
  }
  if (known && sat.system == GnssSystem::Galileo && (version < 2 || sigId == 1) && numWords >= 8) {
    std::array<std::uint32_t, 8> page;
    for (int i = 0; i < 8; ++i) page[i] = word(i);
    const auto result = inav_.addPage(sat, page, eph);
    if (result == GalileoInavDecoder::Result::NewEphemeris) log_.nav.kepler.push_back(eph);
    if (result == GalileoInavDecoder::Result::Invalid) ++log_.counts.navRejected;
    return;
  }
  ++log_.counts.sfrbxSkipped;
}

void UbxDecoder::finish() {
  if (const std::size_t n = splitter_.pending()) {
    warn(splitter_.pendingOffset(), "truncated UBX frame at the end (" + std::to_string(n) + " bytes); skipped");
  }
  splitter_.finish();
  log_.stream = splitter_.stats();
  log_.counts.unmappedMeasurements = rawx_.droppedMeasurements();
  log_.counts.droppedValues = rawx_.droppedValues();
  if (log_.counts.droppedValues > 0 && warnings_)
    warnings_->warn(kCategory, std::to_string(log_.counts.droppedValues) +
                                   " RXM-RAWX values not finite or beyond 1e9 (RINEX cannot hold them); left out",
                    name_);
  setObservedTypes(log_.header, log_.epochs);
  log_.header.glonassChannels = rawx_.glonassChannels();
}

UbxLog decodeUbxBytes(const std::vector<std::uint8_t>& bytes, const std::string& name, WarningLog* warnings) {
  if (bytes.empty()) throw Error("empty UBX file", name);
  UbxDecoder decoder(name, warnings);
  decoder.feed(bytes.data(), bytes.size());
  decoder.finish();
  if (decoder.log().stream.frames == 0)
    throw Error("no UBX frame with a valid checksum in " + std::to_string(bytes.size()) + " bytes", name);
  return decoder.takeLog();
}

UbxLog readUbxFile(const std::string& path, WarningLog* warnings) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open UBX file", path);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error("read error", path);
  return decodeUbxBytes(bytes, path, warnings);
}

}  // namespace slipguard::gnss
