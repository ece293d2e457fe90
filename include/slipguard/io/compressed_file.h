#pragma once
// Opening an input file whatever its compression: gzip (.gz, RFC 1952, magic 1f 8b) and Unix
// compress (.Z, LZW, magic 1f 9d) are decompressed as they are read (through libarchive's raw
// format), anything else is read as it is. Chosen by the first bytes, not by the name.
#include <memory>
#include <streambuf>
#include <string>

namespace slipguard::io {

enum class Compression { None, Gzip, UnixCompress };

/// The compression of the file at `path`, from its first two bytes; throws slipguard::Error if
/// the file cannot be opened.
Compression detectCompression(const std::string& path);

/// A stream buffer over the decompressed bytes of `path`; throws slipguard::Error if the file
/// cannot be opened. A read error or a truncated or corrupt compressed stream throws
/// slipguard::Error (naming the file) from the buffer's reads: set badbit in the exceptions() of
/// an istream on it to see it.
std::unique_ptr<std::streambuf> openDecompressed(const std::string& path, Compression* found = nullptr);

const char* compressionName(Compression c);

}  // namespace slipguard::io
