#pragma once
// Splits an RTCM 3 byte stream into messages (RTCM 10403.3 section 4, "transport layer": preamble
// 0xD3, 6 reserved bits, a 10-bit message length, the message, and a 24-bit CRC-24Q over
// preamble..message). Transport apart from format: the splitter is fed whatever chunks a file,
// serial port or NTRIP socket delivers and keeps a partial frame between calls. A frame whose CRC
// fails is counted and the search for the next preamble restarts one byte after its start, so a
// frame hidden inside a corrupted one is kept.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace slipguard::gnss {

struct Rtcm3Frame {
  int messageNumber = 0;              // DF002, the first 12 bits of the message (0 if shorter)
  std::vector<std::uint8_t> payload;  // the message, without header and CRC
  std::uint64_t offset = 0;           // byte offset of the frame's preamble in the stream
};

/// What the splitter saw, for warnings and tests.
struct Rtcm3StreamStats {
  std::uint64_t bytes = 0;         // bytes fed
  std::uint64_t frames = 0;        // frames with a good CRC
  std::uint64_t badCrcs = 0;       // frames dropped for a CRC mismatch
  std::uint64_t skippedBytes = 0;  // bytes outside any good frame (noise, bad frames, other protocols)
};

class Rtcm3FrameSplitter {
 public:
  using FrameHandler = std::function<void(const Rtcm3Frame&)>;
  using ErrorHandler = std::function<void(std::uint64_t offset)>;

  explicit Rtcm3FrameSplitter(FrameHandler onFrame, ErrorHandler onBadCrc = {});

  void feed(const std::uint8_t* data, std::size_t size);
  /// Bytes held back as the start of an incomplete frame; finish() counts them as skipped.
  std::size_t pending() const { return buffer_.size() - start_; }
  std::size_t finish();
  std::uint64_t pendingOffset() const { return consumed_ + start_; }
  const Rtcm3StreamStats& stats() const { return stats_; }

 private:
  void scan();

  FrameHandler onFrame_;
  ErrorHandler onBadCrc_;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;
  std::uint64_t consumed_ = 0;
  Rtcm3StreamStats stats_;
};

/// CRC-24Q (RTCM 10403.3 section 4.2; generator 0x1864CFB, initial value 0) of `size` bytes
/// (galileo_inav.h has the same CRC over a string of single bits).
std::uint32_t rtcm3Crc24q(const std::uint8_t* data, std::size_t size);
/// A complete frame (preamble, length, CRC) around `message` (at most 1023 bytes).
std::vector<std::uint8_t> makeRtcm3Frame(const std::vector<std::uint8_t>& message);

}  // namespace slipguard::gnss
