// Decompressing input: libarchive with its raw format (one unnamed entry, the decompressed
// file) and the gzip and compress filters; plain files through std::filebuf.
#include "slipguard/io/compressed_file.h"

#include "slipguard/core/error.h"

#include <archive.h>

#include <array>
#include <fstream>

namespace slipguard::io {

namespace {

class ArchiveStreamBuf : public std::streambuf {
 public:
  explicit ArchiveStreamBuf(const std::string& path) : path_(path), archive_(archive_read_new()) {
    if (!archive_) throw Error("cannot allocate a decompressor", path_);
    archive_read_support_filter_gzip(archive_);
    archive_read_support_filter_compress(archive_);
    archive_read_support_format_raw(archive_);
    if (archive_read_open_filename(archive_, path_.c_str(), buffer_.size()) != ARCHIVE_OK) fail("cannot read the compressed file");
    archive_entry* entry = nullptr;
    if (archive_read_next_header(archive_, &entry) != ARCHIVE_OK) fail("cannot read the compressed data");
  }
  ~ArchiveStreamBuf() override { archive_read_free(archive_); }
  ArchiveStreamBuf(const ArchiveStreamBuf&) = delete;
  ArchiveStreamBuf& operator=(const ArchiveStreamBuf&) = delete;

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    const la_ssize_t n = archive_read_data(archive_, buffer_.data(), buffer_.size());
    if (n < 0) fail("cannot decompress (truncated or corrupt)");
    if (n == 0) return traits_type::eof();
    setg(buffer_.data(), buffer_.data(), buffer_.data() + n);
    return traits_type::to_int_type(*gptr());
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    const char* detail = archive_error_string(archive_);
    throw Error(what + (detail ? std::string(": ") + detail : std::string()), path_);
  }

  std::string path_;
  archive* archive_;
  std::array<char, 1 << 16> buffer_{};
};

}  // namespace

Compression detectCompression(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open file", path);
  unsigned char magic[2] = {0, 0};
  in.read(reinterpret_cast<char*>(magic), 2);
  if (in.gcount() == 2 && magic[0] == 0x1f && magic[1] == 0x8b) return Compression::Gzip;
  if (in.gcount() == 2 && magic[0] == 0x1f && magic[1] == 0x9d) return Compression::UnixCompress;
  return Compression::None;
}

std::unique_ptr<std::streambuf> openDecompressed(const std::string& path, Compression* found) {
  const Compression c = detectCompression(path);
  if (found) *found = c;
  if (c != Compression::None) return std::make_unique<ArchiveStreamBuf>(path);
  auto file = std::make_unique<std::filebuf>();
  if (!file->open(path, std::ios::in | std::ios::binary)) throw Error("cannot open file", path);
  return file;
}

const char* compressionName(Compression c) {
  switch (c) {
    case Compression::Gzip: return "gzip";
    case Compression::UnixCompress: return "compress";
    case Compression::None: break;
  }
  return "none";
}

}  // namespace slipguard::io
