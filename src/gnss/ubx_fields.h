#pragma once
// Little-endian UBX payload fields (Interface Description 3.3 "UBX payload definition": U1..U4,
// I1..I4, R4, R8 in little-endian order), independent of the host's byte order.
#include <cstdint>
#include <cstring>

namespace slipguard::gnss::detail {

inline std::uint16_t u2(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
inline std::uint32_t u4(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline std::uint64_t u8(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(u4(p)) | (static_cast<std::uint64_t>(u4(p + 4)) << 32);
}
inline float r4(const std::uint8_t* p) {
  const std::uint32_t bits = u4(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
inline double r8(const std::uint8_t* p) {
  const std::uint64_t bits = u8(p);
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

}  // namespace slipguard::gnss::detail
