// libFuzzer target: any bytes given to the RTCM 3 decoder must end in epochs, ephemerides (Kepler
// and GLONASS), a base position and antenna descriptor, counted warnings, or a slipguard::Error; anything else (another exception, a
// sanitizer report, a hang, epochs out of time order, a value without its code, a different
// result when the same bytes arrive in two chunks) is a bug. Random bytes rarely pass the
// CRC-24Q, so half the inputs are framed here (preamble, length, CRC around the fuzzer's bytes)
// to reach the message decoders.
#include "slipguard/core/error.h"
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/rtcm3_reader.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace {

std::vector<std::uint8_t> framed(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the message number's low bits so every decoder is reached.
  static const int kNumbers[] = {1074, 1075, 1076, 1077, 1084, 1085, 1086, 1087, 1094, 1095, 1096, 1097,
                                 1114, 1115, 1116, 1117, 1124, 1125, 1126, 1127, 1005, 1006, 1019, 1230,
                                 1020, 1042, 1044, 1045, 1046, 1007, 1008, 1033};
  std::vector<std::uint8_t> out;
  std::size_t i = 0;
  while (i < size) {
    const int number = kNumbers[data[i] % (sizeof kNumbers / sizeof kNumbers[0])];
    const std::size_t n = std::min<std::size_t>(size - i - 1, 1 + data[i] * 3u);
    std::vector<std::uint8_t> message(n + 2, 0);
    message[0] = static_cast<std::uint8_t>(number >> 4);
    message[1] = static_cast<std::uint8_t>((number & 0xF) << 4);
    for (std::size_t k = 0; k < n; ++k) {
      message[1 + k] |= static_cast<std::uint8_t>(data[i + 1 + k] >> 4);
      message[2 + k] = static_cast<std::uint8_t>(data[i + 1 + k] << 4);
    }
    const auto frame = slipguard::gnss::makeRtcm3Frame(message);
    out.insert(out.end(), frame.begin(), frame.end());
    i += n + 1;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4 * 1023) return 0;
  const std::vector<std::uint8_t> bytes =
      size > 0 && (data[0] & 1) ? framed(data + 1, size - 1) : std::vector<std::uint8_t>(data, data + size);
  const slipguard::GpsTime approx = slipguard::GpsTime::fromWeekSow(2381, 300000.0);
  slipguard::WarningLog warnings;
  warnings.setSink(nullptr);
  std::size_t epochs = 0;
  try {
    const auto log = slipguard::gnss::decodeRtcm3Bytes(bytes, "fuzz.rtcm3", approx, &warnings);
    for (std::size_t i = 0; i < log.epochs.size(); ++i) {
      if (i > 0 && !(log.epochs[i].time > log.epochs[i - 1].time)) __builtin_trap();  // time order
      for (const auto& sat : log.epochs[i].satellites)
        for (const auto& [code, value] : sat.values)
          if (code.size() != 3 || !value.valid()) __builtin_trap();  // a kept value has its code
    }
    for (const auto& e : log.nav.kepler)
      if (!(e.sqrtA >= 0.0) || e.sat.prn <= 0 || std::abs(e.toe - e.toc) > 302400.0) __builtin_trap();
    for (const auto& g : log.nav.glonass)  // a GLONASS record within its slot, channel and week
      if (g.sat.prn < 1 || g.sat.prn > 24 || g.frequencyChannel < -7 || g.frequencyChannel > 13 ||
          !(g.messageFrameTime >= 0.0 && g.messageFrameTime < 604800.0))
        __builtin_trap();
    if (log.antenna && log.antenna->antenna.size() > 255) __builtin_trap();
    epochs = log.epochs.size();
  } catch (const slipguard::Error&) {
    // Bad input reported with its name: the expected outcome for most inputs.
  }
  slipguard::gnss::Rtcm3Decoder decoder("fuzz.rtcm3", approx);
  decoder.feed(bytes.data(), bytes.size() / 2);
  decoder.feed(bytes.data() + bytes.size() / 2, bytes.size() - bytes.size() / 2);
  decoder.finish();
  if (decoder.log().stream.frames > 0 && decoder.log().epochs.size() != epochs) __builtin_trap();
  return 0;
}
