#include "slipguard/gnss/rtcm3_frame.h"

#include "slipguard/core/error.h"

#include <algorithm>
#include <utility>

namespace slipguard::gnss {
namespace {
constexpr std::uint8_t kPreamble = 0xD3;
constexpr std::size_t kHeader = 3, kCrc = 3;
}  // namespace

std::uint32_t rtcm3Crc24q(const std::uint8_t* data, std::size_t size) {
  std::uint32_t crc = 0;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= static_cast<std::uint32_t>(data[i]) << 16;
    for (int b = 0; b < 8; ++b) {
      crc <<= 1;
      if (crc & 0x1000000u) crc ^= 0x1864CFBu;
    }
  }
  return crc & 0xFFFFFFu;
}

std::vector<std::uint8_t> makeRtcm3Frame(const std::vector<std::uint8_t>& message) {
  if (message.size() > 1023) throw Error("RTCM 3 message of " + std::to_string(message.size()) + " bytes (at most 1023)");
  std::vector<std::uint8_t> f(kHeader + message.size() + kCrc);
  f[0] = kPreamble;
  f[1] = static_cast<std::uint8_t>(message.size() >> 8);  // 6 reserved bits 0, length bits 9-8
  f[2] = static_cast<std::uint8_t>(message.size() & 0xFF);
  std::copy(message.begin(), message.end(), f.begin() + kHeader);
  const std::size_t n = kHeader + message.size();
  const std::uint32_t crc = rtcm3Crc24q(f.data(), n);
  f[n] = static_cast<std::uint8_t>(crc >> 16);
  f[n + 1] = static_cast<std::uint8_t>((crc >> 8) & 0xFF);
  f[n + 2] = static_cast<std::uint8_t>(crc & 0xFF);
  return f;
}

Rtcm3FrameSplitter::Rtcm3FrameSplitter(FrameHandler onFrame, ErrorHandler onBadCrc)
    : onFrame_(std::move(onFrame)), onBadCrc_(std::move(onBadCrc)) {}

void Rtcm3FrameSplitter::feed(const std::uint8_t* data, std::size_t size) {
  stats_.bytes += size;
  buffer_.insert(buffer_.end(), data, data + size);
  scan();
  if (start_ > 0) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    consumed_ += start_;
    start_ = 0;
  }
}

void Rtcm3FrameSplitter::scan() {
  Rtcm3Frame frame;
  while (buffer_.size() > start_) {
    const std::uint8_t* p = buffer_.data() + start_;
    // The 6 bits after the preamble are reserved (0): a cheap first test against noise.
    if (p[0] != kPreamble || (buffer_.size() - start_ >= 2 && (p[1] & 0xFC) != 0)) {
      ++start_;
      ++stats_.skippedBytes;
      continue;
    }
    if (buffer_.size() - start_ < kHeader) return;
    const std::size_t length = (static_cast<std::size_t>(p[1] & 0x03) << 8) | p[2];
    const std::size_t total = kHeader + length + kCrc;
    if (buffer_.size() - start_ < total) return;
    const std::uint32_t crc = rtcm3Crc24q(p, kHeader + length);
    const std::uint32_t sent = (static_cast<std::uint32_t>(p[total - 3]) << 16) |
                               (static_cast<std::uint32_t>(p[total - 2]) << 8) | p[total - 1];
    if (crc != sent) {
      ++stats_.badCrcs;
      if (onBadCrc_) onBadCrc_(consumed_ + start_);
      ++start_;  // resynchronise from the next byte: the length itself may be the garbled part
      ++stats_.skippedBytes;
      continue;
    }
    frame.payload.assign(p + kHeader, p + kHeader + length);
    frame.messageNumber = length >= 2 ? (frame.payload[0] << 4) | (frame.payload[1] >> 4) : 0;
    frame.offset = consumed_ + start_;
    start_ += total;
    ++stats_.frames;
    onFrame_(frame);
  }
}

std::size_t Rtcm3FrameSplitter::finish() {
  const std::size_t n = pending();
  stats_.skippedBytes += n;
  consumed_ += buffer_.size();
  buffer_.clear();
  start_ = 0;
  return n;
}

}  // namespace slipguard::gnss
