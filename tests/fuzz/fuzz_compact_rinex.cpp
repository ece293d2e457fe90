// libFuzzer target: any bytes given to CompactRinexDecoder must end in RINEX lines or a
// slipguard::Error; the lines it gives must in turn end in epochs, counted warnings or a
// slipguard::Error in RinexObsReader. The first byte picks a CRINEX 1.0 or 3.0 header put in
// front of the rest (bytes that start with their own CRINEX header are taken as they are), so
// the fuzzer spends its time in the data records.
#include "slipguard/core/error.h"
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/compact_rinex_decoder.h"
#include "slipguard/gnss/rinex_obs_reader.h"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

namespace {

const char* kHeader1 =
    "1.0                 COMPACT RINEX FORMAT                    CRINEX VERS   / TYPE\n"
    "RNX2CRX ver.4.0.7                       02-Jan-21 00:01     CRINEX PROG / DATE\n"
    "     2.11           OBSERVATION DATA    M (MIXED)           RINEX VERSION / TYPE\n"
    "     4    L1    L2    C1    P2                              # / TYPES OF OBSERV\n"
    "  2021     1     1     0     0    0.0000000     GPS         TIME OF FIRST OBS\n"
    "                                                            END OF HEADER\n";
const char* kHeader3 =
    "3.0                 COMPACT RINEX FORMAT                    CRINEX VERS   / TYPE\n"
    "RNX2CRX ver.4.0.7                       28-Dec-21 01:01     CRINEX PROG / DATE\n"
    "     3.04           OBSERVATION DATA    M: MIXED            RINEX VERSION / TYPE\n"
    "G    3 C1C L1C S1C                                          SYS / # / OBS TYPES\n"
    "E    2 C1C L1C                                              SYS / # / OBS TYPES\n"
    "  2021    12    21     0     0    0.0000000     GPS         TIME OF FIRST OBS\n"
    "                                                            END OF HEADER\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  if (text.rfind("1.0 ", 0) != 0 && text.rfind("3.0 ", 0) != 0) {
    const bool v3 = size > 0 && (data[0] & 1);
    text = std::string(v3 ? kHeader3 : kHeader1) + (size > 0 ? text.substr(1) : std::string());
  }
  std::string decoded;
  try {
    std::istringstream in(text);
    slipguard::gnss::CompactRinexDecoder decoder(in, "fuzz.crx");
    for (std::string line; decoder.nextLine(line);) {
      if (line.find('\n') != std::string::npos) __builtin_trap();  // one line at a time
      decoded += line + "\n";
      if (decoded.size() > (1u << 22)) break;  // bounded: a few bytes cannot make megabytes of RINEX
    }
  } catch (const slipguard::Error&) {
    return 0;  // bad input reported with file and line
  }
  slipguard::WarningLog warnings;
  warnings.setSink(nullptr);
  try {
    std::istringstream in(decoded);
    slipguard::gnss::RinexObsReader reader(in, "fuzz.obs", &warnings);
    slipguard::gnss::ObservationEpoch epoch;
    while (reader.next(epoch)) {
    }
  } catch (const slipguard::Error&) {
  }
  return 0;
}
