#pragma once
// Bit fields of broadcast navigation messages: MSB-first bit strings as the ICDs number them
// (IS-GPS-200 20.3.2, Galileo OS SIS ICD 4.3), read as unsigned or two's-complement integers.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace slipguard::gnss::detail {

class NavigationBits {
 public:
  /// Appends the `count` low bits of `value`, most significant first.
  void append(std::uint64_t value, int count) {
    for (int i = count - 1; i >= 0; --i) bits_.push_back(static_cast<std::uint8_t>((value >> i) & 1u));
  }
  std::size_t size() const { return bits_.size(); }
  /// `count` (<= 64) bits from `position` as an unsigned integer; 0 beyond the end.
  std::uint64_t unsignedField(std::size_t position, int count) const {
    std::uint64_t v = 0;
    for (int i = 0; i < count; ++i) {
      const std::size_t k = position + static_cast<std::size_t>(i);
      v = (v << 1) | (k < bits_.size() ? bits_[k] : 0u);
    }
    return v;
  }
  /// The same as a two's-complement signed integer.
  std::int64_t signedField(std::size_t position, int count) const {
    const std::uint64_t u = unsignedField(position, count);
    const std::uint64_t sign = std::uint64_t{1} << (count - 1);
    return static_cast<std::int64_t>(u ^ sign) - static_cast<std::int64_t>(sign);
  }
  const std::vector<std::uint8_t>& bits() const { return bits_; }

 private:
  std::vector<std::uint8_t> bits_;
};

}  // namespace slipguard::gnss::detail
