#pragma once
// Bytes from a file, standard input, a TCP server, an NTRIP caster or a serial port
// (io/stream_uri.h), read with a timeout so a silent stream never blocks its reader for good.
// Plain POSIX: open/read, sockets, poll, termios. The format of the bytes is not known here
// (gnss/observation_stream.h decodes them).
#include "slipguard/core/error.h"
#include "slipguard/io/stream_uri.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace slipguard::io {

/// A stream that could not be opened or was refused. `fatal`: retrying cannot help (an NTRIP
/// caster without the mountpoint, wrong credentials, a file that does not exist); otherwise the
/// peer may come back (connection refused, a timeout, a serial port not there yet).
class StreamError : public Error {
 public:
  StreamError(const std::string& message, const std::string& uri, bool fatal) : Error(message, uri), fatal_(fatal) {}
  bool fatal() const { return fatal_; }

 private:
  bool fatal_;
};

class ByteSource {
 public:
  enum class Status { Data, Timeout, Closed };
  virtual ~ByteSource() = default;
  /// Appends what is there (at most `max` bytes) to `out`, waiting at most `timeoutS` for the
  /// first; Closed at the end of a file or when the peer closed the connection.
  virtual Status read(std::vector<std::uint8_t>& out, std::size_t max, double timeoutS) = 0;
};

struct ByteSourceOptions {
  double connectTimeoutS = 5.0;
  // NTRIP: a GGA sentence (without CR LF) sent upstream every ggaIntervalS once connected, for
  // casters that choose the stream by the rover's position; none when 0 or when gga returns "".
  double ggaIntervalS = 0;
  std::function<std::string()> gga;
};

/// Opens `uri`: throws StreamError (fatal or not) when it cannot.
std::unique_ptr<ByteSource> openByteSource(const StreamUri& uri, const ByteSourceOptions& options = {});

/// Implementations (io/fd_byte_source.cpp, io/ntrip_client.cpp, io/serial_port.cpp); each
/// throws StreamError as openByteSource does.
std::unique_ptr<ByteSource> openFileSource(const StreamUri& uri);
std::unique_ptr<ByteSource> openTcpSource(const StreamUri& uri, const ByteSourceOptions& options);
std::unique_ptr<ByteSource> openNtripSource(const StreamUri& uri, const ByteSourceOptions& options);
std::unique_ptr<ByteSource> openSerialSource(const StreamUri& uri);

/// The NTRIP request and the caster's answer over a connected socket `fd` (owned from here on);
/// for openNtripSource and the fuzzer.
std::unique_ptr<ByteSource> ntripOverSocket(int fd, const StreamUri& uri, const ByteSourceOptions& options);

/// A connected TCP socket to host:port (numeric or a name), waiting at most `timeoutS`; the
/// descriptor, or a (non-fatal) StreamError naming `uri`.
int connectTcp(const std::string& host, int port, double timeoutS, const std::string& uri);

/// Reads from a descriptor with poll(): the shared core of the file, socket and serial sources.
/// Owns (closes) the descriptor.
class FdByteSource : public ByteSource {
 public:
  explicit FdByteSource(int fd) : fd_(fd) {}
  ~FdByteSource() override;
  FdByteSource(const FdByteSource&) = delete;
  FdByteSource& operator=(const FdByteSource&) = delete;
  Status read(std::vector<std::uint8_t>& out, std::size_t max, double timeoutS) override;
  int fd() const { return fd_; }

 private:
  int fd_;
};

}  // namespace slipguard::io
