// libFuzzer target: any bytes as an NTRIP caster's answer (through a socket pair, as the
// client reads a caster) and as a stream URI must end in data bytes or a slipguard::Error
// (StreamError for the caster); another exception, a sanitizer report or a hang is a bug.
#include "slipguard/core/error.h"
#include "slipguard/io/byte_source.h"
#include "slipguard/io/stream_uri.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <sys/socket.h>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipguard;
  try {
    io::parseStreamUri(std::string(reinterpret_cast<const char*>(data), size), "/base");
  } catch (const Error&) {
  }
  int pair[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM, 0, pair) != 0) return 0;
  // The answer is all there before the request is sent (the socket buffer holds 16 KB inputs).
  if (::write(pair[1], data, size) != static_cast<ssize_t>(size)) {
    ::close(pair[0]);
    ::close(pair[1]);
    return 0;
  }
  ::shutdown(pair[1], SHUT_WR);
  const io::StreamUri uri = io::parseStreamUri("ntrip://user:pw@127.0.0.1:2101/MOUNT");
  io::ByteSourceOptions options;
  options.connectTimeoutS = 0.2;
  try {
    auto source = io::ntripOverSocket(pair[0], uri, options);  // owns pair[0] from here on
    std::vector<std::uint8_t> out;
    while (source->read(out, 4096, 0.05) == io::ByteSource::Status::Data)
      if (out.size() > size) __builtin_trap();  // the body is never longer than the answer
  } catch (const Error&) {
  }
  ::close(pair[1]);
  return 0;
}
