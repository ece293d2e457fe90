#include "slipguard/gnss/rtcm3_antenna.h"

#include "rtcm3_bits.h"

#include <algorithm>

namespace slipguard::gnss {
namespace {

constexpr std::size_t kMaxCharacters = 31;  // DF029 / DF032 / DF227 / DF229 / DF231 range 0-31

// A counted string: 8-bit count, then that many characters.
std::string readCounted(detail::BitReader& r) {
  const auto n = static_cast<std::size_t>(r.u(8));
  std::string s;
  for (std::size_t i = 0; i < n && !r.overrun(); ++i) s.push_back(static_cast<char>(r.u(8)));
  return s;
}

void writeCounted(detail::BitWriter& w, const std::string& s) {
  const std::size_t n = std::min(s.size(), kMaxCharacters);
  w.u(n, 8);
  for (std::size_t i = 0; i < n; ++i) w.u(static_cast<std::uint8_t>(s[i]), 8);
}

}  // namespace

bool decodeRtcm3AntennaDescriptor(const std::vector<std::uint8_t>& payload, Rtcm3AntennaDescriptor& out,
                                  std::string& problem) {
  detail::BitReader r(payload);
  const int number = static_cast<int>(r.u(12));  // DF002
  if (number != 1007 && number != 1008 && number != 1033) {
    problem = "message " + std::to_string(number) + " is no antenna descriptor";
    return false;
  }
  Rtcm3AntennaDescriptor d = out;
  d.station = static_cast<int>(r.u(12));  // DF003
  d.antenna = readCounted(r);             // DF029, DF030
  d.setupId = static_cast<int>(r.u(8));   // DF031
  if (number != 1007) d.antennaSerial = readCounted(r);  // DF032, DF033
  if (number == 1033) {
    d.receiverType = readCounted(r);      // DF227, DF228
    d.receiverFirmware = readCounted(r);  // DF229, DF230
    d.receiverSerial = readCounted(r);    // DF231, DF232
    d.hasReceiver = true;
  }
  if (r.overrun()) {
    problem = std::to_string(number) + " of " + std::to_string(payload.size()) +
              " bytes is shorter than its character counts say";
    return false;
  }
  out = d;
  return true;
}

std::vector<std::uint8_t> encodeRtcm3AntennaDescriptor(const Rtcm3AntennaDescriptor& d) {
  detail::BitWriter w;
  w.u(1033, 12);
  w.u(static_cast<std::uint64_t>(d.station) & 0xFFFu, 12);
  writeCounted(w, d.antenna);
  w.u(static_cast<std::uint64_t>(d.setupId) & 0xFFu, 8);
  writeCounted(w, d.antennaSerial);
  writeCounted(w, d.receiverType);
  writeCounted(w, d.receiverFirmware);
  writeCounted(w, d.receiverSerial);
  return w.bytes();
}

}  // namespace slipguard::gnss
