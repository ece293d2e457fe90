#pragma once
// The text of a RINEX file as every RINEX reader sees it, whatever the file holds: plain, gzip
// or Unix compress (io/compressed_file.h), and Hatanaka Compact RINEX 1.0 / 3.0 decoded to
// RINEX (compact_rinex_decoder.h), each chosen by content (magic bytes, first line), not name.
// Read as a stream: nothing is held in memory beyond a buffer and one epoch.
#include "slipguard/gnss/compact_rinex_decoder.h"
#include "slipguard/io/compressed_file.h"

#include <istream>
#include <memory>
#include <string>

namespace slipguard::gnss {

class RinexInput {
 public:
  /// Opens `path`; throws slipguard::Error if it cannot be opened or a CRINEX header is broken.
  /// Errors met later (a truncated gzip stream, a corrupt CRINEX epoch) are thrown as
  /// slipguard::Error from the stream's reads, with the file and the CRINEX line.
  explicit RinexInput(const std::string& path);
  ~RinexInput();
  RinexInput(const RinexInput&) = delete;
  RinexInput& operator=(const RinexInput&) = delete;

  std::istream& stream() { return *stream_; }
  io::Compression compression() const { return compression_; }
  bool compactRinex() const { return decoder_ != nullptr; }

 private:
  io::Compression compression_ = io::Compression::None;
  std::unique_ptr<std::streambuf> file_;       // the decompressed bytes
  std::unique_ptr<std::streambuf> prefixed_;   // the first line read to detect CRINEX, then the rest
  std::unique_ptr<std::istream> crinex_;       // what the decoder reads
  std::unique_ptr<CompactRinexDecoder> decoder_;
  std::unique_ptr<std::streambuf> decoded_;
  std::unique_ptr<std::istream> stream_;
};

/// The whole text of a RINEX file through RinexInput (navigation files: small).
std::string readRinexText(const std::string& path);

}  // namespace slipguard::gnss
