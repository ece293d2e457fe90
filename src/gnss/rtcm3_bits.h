#pragma once
// Big-endian bit fields of an RTCM 3 message (RTCM 10403.3 section 3.4: data fields are packed
// most significant bit first, signed fields in two's complement, "intS" sign-magnitude only
// where the standard says so, e.g. the GLONASS fields DF104-DF136).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace slipguard::gnss::detail {

/// Reads fields in order from a payload; reading past the end sets `overrun` and returns 0, so
/// a truncated message is detected once, after its last field.
class BitReader {
 public:
  BitReader(const std::uint8_t* data, std::size_t bytes) : data_(data), bits_(bytes * 8) {}
  explicit BitReader(const std::vector<std::uint8_t>& v) : BitReader(v.data(), v.size()) {}

  std::uint64_t u(int n) {
    if (n <= 0 || n > 64 || pos_ + static_cast<std::size_t>(n) > bits_) {
      overrun_ = true;
      pos_ = bits_;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i, ++pos_) v = (v << 1) | ((data_[pos_ >> 3] >> (7 - (pos_ & 7))) & 1u);
    return v;
  }
  /// Two's complement signed field of n bits.
  std::int64_t s(int n) {
    const std::uint64_t v = u(n);
    if (n < 64 && (v >> (n - 1)) & 1u) return static_cast<std::int64_t>(v) - (std::int64_t{1} << n);
    return static_cast<std::int64_t>(v);
  }
  /// Sign-magnitude field of n bits (sign bit first).
  std::int64_t sm(int n) {
    const bool negative = u(1);
    const auto m = static_cast<std::int64_t>(u(n - 1));
    return negative ? -m : m;
  }
  void skip(int n) { u(n); }
  std::size_t position() const { return pos_; }
  bool overrun() const { return overrun_; }

 private:
  const std::uint8_t* data_;
  std::size_t bits_;
  std::size_t pos_ = 0;
  bool overrun_ = false;
};

/// Appends fields most significant bit first (the encoder's side of BitReader).
class BitWriter {
 public:
  void u(std::uint64_t v, int n) {
    for (int i = n - 1; i >= 0; --i) {
      if ((bit_ & 7) == 0) bytes_.push_back(0);
      if ((v >> i) & 1u) bytes_.back() |= static_cast<std::uint8_t>(0x80u >> (bit_ & 7));
      ++bit_;
    }
  }
  void s(std::int64_t v, int n) { u(static_cast<std::uint64_t>(v) & (n == 64 ? ~0ull : ((1ull << n) - 1)), n); }
  void sm(std::int64_t v, int n) {
    u(v < 0 ? 1 : 0, 1);
    u(static_cast<std::uint64_t>(v < 0 ? -v : v), n - 1);
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
  std::size_t bit_ = 0;
};

}  // namespace slipguard::gnss::detail
