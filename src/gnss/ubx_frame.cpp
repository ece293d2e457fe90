#include "slipguard/gnss/ubx_frame.h"

#include <algorithm>
#include <utility>

namespace slipguard::gnss {
namespace {
constexpr std::uint8_t kSync1 = 0xB5, kSync2 = 0x62;
constexpr std::size_t kHeader = 6, kChecksum = 2;
}  // namespace

std::uint16_t ubxChecksum(const std::uint8_t* data, std::size_t size) {
  std::uint8_t a = 0, b = 0;
  for (std::size_t i = 0; i < size; ++i) {
    a = static_cast<std::uint8_t>(a + data[i]);
    b = static_cast<std::uint8_t>(b + a);
  }
  return static_cast<std::uint16_t>(a | (b << 8));
}

std::vector<std::uint8_t> makeUbxFrame(std::uint8_t messageClass, std::uint8_t messageId,
                                       const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> f(kHeader + payload.size() + kChecksum);
  f[0] = kSync1, f[1] = kSync2, f[2] = messageClass, f[3] = messageId;
  f[4] = static_cast<std::uint8_t>(payload.size() & 0xFF), f[5] = static_cast<std::uint8_t>(payload.size() >> 8);
  std::copy(payload.begin(), payload.end(), f.begin() + kHeader);
  const std::uint16_t ck = ubxChecksum(f.data() + 2, f.size() - 4);
  f[f.size() - 2] = static_cast<std::uint8_t>(ck & 0xFF);
  f[f.size() - 1] = static_cast<std::uint8_t>(ck >> 8);
  return f;
}

UbxFrameSplitter::UbxFrameSplitter(FrameHandler onFrame, ErrorHandler onBadChecksum)
    : onFrame_(std::move(onFrame)), onBadChecksum_(std::move(onBadChecksum)) {}

void UbxFrameSplitter::feed(const std::uint8_t* data, std::size_t size) {
  stats_.bytes += size;
  buffer_.insert(buffer_.end(), data, data + size);
  scan();
  // Drop what is consumed so the buffer holds at most one partial frame.
  if (start_ > 0) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    consumed_ += start_;
    start_ = 0;
  }
}

void UbxFrameSplitter::scan() {
  UbxFrame frame;
  while (buffer_.size() > start_) {
    const std::uint8_t* p = buffer_.data() + start_;
    if (p[0] != kSync1 || (buffer_.size() - start_ >= 2 && p[1] != kSync2)) {
      ++start_;
      ++stats_.skippedBytes;
      continue;
    }
    if (buffer_.size() - start_ < kHeader) return;  // wait for the rest of the header
    const std::size_t length = p[4] | (static_cast<std::size_t>(p[5]) << 8);
    if (length > kMaxPayload) {
      ++stats_.oversized;
      ++start_;
      ++stats_.skippedBytes;
      continue;
    }
    const std::size_t total = kHeader + length + kChecksum;
    if (buffer_.size() - start_ < total) return;  // wait for the rest
    const std::uint16_t ck = ubxChecksum(p + 2, kHeader - 2 + length);
    if (p[total - 2] != (ck & 0xFF) || p[total - 1] != (ck >> 8)) {
      ++stats_.badChecksums;
      if (onBadChecksum_) onBadChecksum_(consumed_ + start_);
      ++start_;  // resynchronise from the next byte: the length itself may be the garbled part
      ++stats_.skippedBytes;
      continue;
    }
    frame.messageClass = p[2];
    frame.messageId = p[3];
    frame.payload.assign(p + kHeader, p + kHeader + length);
    frame.offset = consumed_ + start_;
    start_ += total;
    ++stats_.frames;
    onFrame_(frame);
  }
}

std::size_t UbxFrameSplitter::finish() {
  const std::size_t n = pending();
  stats_.skippedBytes += n;
  consumed_ += buffer_.size();
  buffer_.clear();
  start_ = 0;
  return n;
}

}  // namespace slipguard::gnss
