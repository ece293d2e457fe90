// RinexInput: decompression, then CRINEX detection on the first line, then decoding.
#include "slipguard/gnss/rinex_input.h"

#include <iterator>

namespace slipguard::gnss {

namespace {

// Gives `prefix` first, then what `rest` holds: the first line, taken to look at it, put back.
class PrefixedStreamBuf : public std::streambuf {
 public:
  PrefixedStreamBuf(std::string prefix, std::streambuf& rest) : prefix_(std::move(prefix)), rest_(rest) {
    setg(prefix_.data(), prefix_.data(), prefix_.data() + prefix_.size());
  }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    const std::streamsize n = rest_.sgetn(buffer_, sizeof buffer_);
    if (n <= 0) return traits_type::eof();
    setg(buffer_, buffer_, buffer_ + n);
    return traits_type::to_int_type(*gptr());
  }

 private:
  std::string prefix_;
  std::streambuf& rest_;
  char buffer_[1 << 16];
};

// The decoder's RINEX lines as a byte stream.
class DecodedStreamBuf : public std::streambuf {
 public:
  explicit DecodedStreamBuf(CompactRinexDecoder& decoder) : decoder_(decoder) {}

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (!decoder_.nextLine(line_)) return traits_type::eof();
    line_ += '\n';
    setg(line_.data(), line_.data(), line_.data() + line_.size());
    return traits_type::to_int_type(*gptr());
  }

 private:
  CompactRinexDecoder& decoder_;
  std::string line_;
};

// The first line of `buf` (up to 4096 bytes, with its newline), consumed.
std::string takeFirstLine(std::streambuf& buf) {
  std::string line;
  while (line.size() < 4096) {
    const auto c = buf.sbumpc();
    if (c == std::streambuf::traits_type::eof()) break;
    line += static_cast<char>(c);
    if (c == '\n') break;
  }
  return line;
}

}  // namespace

RinexInput::RinexInput(const std::string& path) {
  file_ = io::openDecompressed(path, &compression_);
  const std::string first = takeFirstLine(*file_);
  prefixed_ = std::make_unique<PrefixedStreamBuf>(first, *file_);
  std::string firstLine = first;
  while (!firstLine.empty() && (firstLine.back() == '\n' || firstLine.back() == '\r')) firstLine.pop_back();
  if (CompactRinexDecoder::isCompactRinex(firstLine)) {
    crinex_ = std::make_unique<std::istream>(prefixed_.get());
    crinex_->exceptions(std::ios::badbit);  // a decompression error is thrown, not a quiet end
    decoder_ = std::make_unique<CompactRinexDecoder>(*crinex_, path);
    decoded_ = std::make_unique<DecodedStreamBuf>(*decoder_);
    stream_ = std::make_unique<std::istream>(decoded_.get());
  } else {
    stream_ = std::make_unique<std::istream>(prefixed_.get());
  }
  stream_->exceptions(std::ios::badbit);  // errors of the buffers below reach the reader
}

RinexInput::~RinexInput() = default;

std::string readRinexText(const std::string& path) {
  RinexInput input(path);
  return std::string(std::istreambuf_iterator<char>(input.stream()), {});
}

}  // namespace slipguard::gnss
