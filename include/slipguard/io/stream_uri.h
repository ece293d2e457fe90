#pragma once
// Where a byte stream comes from or goes to, as written in a solve configuration:
//   PATH or file://PATH                  a file (PATH relative to the config)
//   -                                    standard input
//   tcp://HOST:PORT                      a TCP client (input) / tcp://[HOST]:PORT a server (output)
//   ntrip://[USER:PASSWORD@]HOST[:PORT]/MOUNT    an NTRIP 2 client (HTTP/1.1, Basic auth)
//   ntrip1://[USER:PASSWORD@]HOST[:PORT]/MOUNT   an NTRIP 1 client (HTTP/1.0 request, ICY reply)
//   serial://DEVICE[:BAUD]               a serial port (serial:///dev/ttyUSB0:115200; 8N1, raw)
// NTRIP's port defaults to 2101, a serial port's rate to 115200. User and password may be
// percent-encoded (%40 for '@', %3A for ':').
#include <string>

namespace slipguard::io {

struct StreamUri {
  enum class Kind { File, Stdin, Tcp, Ntrip, Serial };
  Kind kind = Kind::File;
  std::string text;  // as written (for messages; the password masked)
  std::string path;  // File: the path; Serial: the device
  std::string host;  // Tcp, Ntrip ("" for a server on every interface)
  int port = 0;
  std::string user, password, mount;  // Ntrip
  int ntripVersion = 2;
  int baud = 115200;  // Serial

  bool live() const { return kind != Kind::File; }
};

/// True when `text` names a stream rather than a plain file path (a scheme or "-").
bool isStreamUri(const std::string& text);
/// Parses `text`; a relative file path is resolved against `relativeTo` (the config's folder;
/// "" keeps it). Throws slipguard::Error naming `text` for an unknown scheme, a missing host,
/// port or mountpoint, or a port or baud rate out of range.
StreamUri parseStreamUri(const std::string& text, const std::string& relativeTo = "");

}  // namespace slipguard::io
