#pragma once
// Splits a u-blox UBX byte stream into frames (u-blox F9 HPG Interface Description, section
// 3.2 "UBX frame structure": sync 0xB5 0x62, class, id, little-endian length, payload, and an
// 8-bit Fletcher checksum CK_A CK_B over class..payload). Transport apart from format: the
// splitter is fed whatever chunks a file, serial port or socket delivers and keeps a partial
// frame between calls. A frame whose checksum fails is counted and the search for the next
// sync restarts one byte after its start, so a frame hidden inside a corrupted one is kept.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace slipguard::gnss {

struct UbxFrame {
  std::uint8_t messageClass = 0;
  std::uint8_t messageId = 0;
  std::vector<std::uint8_t> payload;
  std::uint64_t offset = 0;  // byte offset of the frame's first sync byte in the stream
};

/// What the splitter saw, for warnings and tests.
struct UbxStreamStats {
  std::uint64_t bytes = 0;          // bytes fed
  std::uint64_t frames = 0;         // frames with a good checksum
  std::uint64_t badChecksums = 0;   // frames dropped for a checksum mismatch
  std::uint64_t oversized = 0;      // headers with a length above kMaxPayload (taken as noise)
  std::uint64_t skippedBytes = 0;   // bytes outside any good frame (noise, bad frames, NMEA ...)
};

class UbxFrameSplitter {
 public:
  /// Payloads above this are taken as a garbled length: the largest message slipguard reads,
  /// RXM-RAWX with 255 measurements, has 16 + 32 * 255 = 8176 bytes.
  static constexpr std::size_t kMaxPayload = 8192;
  using FrameHandler = std::function<void(const UbxFrame&)>;
  /// Called for a frame dropped for its checksum, with its offset (for a warning).
  using ErrorHandler = std::function<void(std::uint64_t offset)>;

  explicit UbxFrameSplitter(FrameHandler onFrame, ErrorHandler onBadChecksum = {});

  /// Consumes `size` bytes; calls the frame handler for every complete good frame.
  void feed(const std::uint8_t* data, std::size_t size);
  /// Bytes held back as the start of an incomplete frame (a truncated last frame at the end of
  /// a file); finish() counts them as skipped and returns how many there were.
  std::size_t pending() const { return buffer_.size() - start_; }
  std::size_t finish();
  /// Offset in the stream of the first pending byte.
  std::uint64_t pendingOffset() const { return consumed_ + start_; }

  const UbxStreamStats& stats() const { return stats_; }

 private:
  void scan();

  FrameHandler onFrame_;
  ErrorHandler onBadChecksum_;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;       // first unconsumed byte of buffer_
  std::uint64_t consumed_ = 0;  // stream offset of buffer_[0]
  UbxStreamStats stats_;
};

/// The UBX checksum (8-bit Fletcher, RFC 1146) of `size` bytes: CK_A in the low byte, CK_B high.
std::uint16_t ubxChecksum(const std::uint8_t* data, std::size_t size);
/// A complete frame with sync, header and checksum around `payload` (for tests and encoders).
std::vector<std::uint8_t> makeUbxFrame(std::uint8_t messageClass, std::uint8_t messageId,
                                       const std::vector<std::uint8_t>& payload);

}  // namespace slipguard::gnss
