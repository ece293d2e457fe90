// libFuzzer target: any bytes given to the UBX decoder must end in epochs and ephemerides,
// counted warnings, or a slipguard::Error; anything else (another exception, a sanitizer
// report, a hang, epochs out of time order, a value without its code, a different result when
// the same bytes arrive in two chunks) is a bug.
#include "slipguard/core/error.h"
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/ubx_reader.h"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  slipguard::WarningLog warnings;
  warnings.setSink(nullptr);
  std::size_t epochs = 0;
  try {
    const auto log = slipguard::gnss::decodeUbxBytes(std::vector<std::uint8_t>(data, data + size), "fuzz.ubx", &warnings);
    for (std::size_t i = 0; i < log.epochs.size(); ++i) {
      if (i > 0 && !(log.epochs[i].time > log.epochs[i - 1].time)) __builtin_trap();  // time order
      for (const auto& sat : log.epochs[i].satellites)
        for (const auto& [code, value] : sat.values)
          if (code.size() != 3 || !value.valid()) __builtin_trap();  // a kept value has its code
    }
    for (const auto& e : log.nav.kepler)
      if (!(e.sqrtA >= 0.0) || e.sat.prn <= 0) __builtin_trap();
    epochs = log.epochs.size();
  } catch (const slipguard::Error&) {
    // Bad input reported with its name: the expected outcome for most inputs.
  }
  // The same bytes in two chunks (a transport delivering them piecewise) decode the same.
  slipguard::gnss::UbxDecoder decoder("fuzz.ubx");
  decoder.feed(data, size / 2);
  decoder.feed(data + size / 2, size - size / 2);
  decoder.finish();
  if (decoder.log().stream.frames > 0 && decoder.log().epochs.size() != epochs) __builtin_trap();
  return 0;
}
