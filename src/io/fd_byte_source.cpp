#include "slipguard/io/byte_source.h"

#include <cerrno>
#include <cmath>
#include <cstring>

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace slipguard::io {

FdByteSource::~FdByteSource() {
  if (fd_ > STDIN_FILENO) ::close(fd_);
}

ByteSource::Status FdByteSource::read(std::vector<std::uint8_t>& out, std::size_t max, double timeoutS) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = static_cast<int>(std::ceil(std::max(0.0, timeoutS) * 1e3));
  int ready = 0;
  do ready = ::poll(&p, 1, ms);
  while (ready < 0 && errno == EINTR);
  if (ready == 0) return Status::Timeout;
  if (ready < 0) return Status::Closed;
  const std::size_t old = out.size();
  out.resize(old + max);
  ssize_t n = 0;
  do n = ::read(fd_, out.data() + old, max);
  while (n < 0 && errno == EINTR);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) n = 0;
  out.resize(old + static_cast<std::size_t>(std::max<ssize_t>(n, 0)));
  if (n > 0) return Status::Data;
  return (p.revents & (POLLHUP | POLLERR)) || n == 0 ? Status::Closed : Status::Timeout;
}

std::unique_ptr<ByteSource> openFileSource(const StreamUri& uri) {
  if (uri.kind == StreamUri::Kind::Stdin) return std::make_unique<FdByteSource>(STDIN_FILENO);
  const int fd = ::open(uri.path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw StreamError(std::string("cannot open: ") + std::strerror(errno), uri.path, true);
  return std::make_unique<FdByteSource>(fd);
}

int connectTcp(const std::string& host, int port, double timeoutS, const std::string& uri) {
  if (host.empty() || port == 0) throw StreamError("a client needs HOST:PORT", uri, true);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* list = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &list);
  if (rc != 0) throw StreamError("cannot resolve host '" + host + "': " + ::gai_strerror(rc), uri, false);
  std::string problem = "no address";
  int fd = -1;
  for (addrinfo* a = list; a && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) continue;
    int r = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (r < 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      r = ::poll(&p, 1, static_cast<int>(timeoutS * 1e3));
      int err = 0;
      socklen_t len = sizeof err;
      if (r == 0) err = ETIMEDOUT;
      else ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      r = err == 0 ? 0 : -1;
      errno = err;
    }
    if (r < 0) {
      problem = std::strerror(errno);
      ::close(fd);
      fd = -1;
    }
  }
  ::freeaddrinfo(list);
  if (fd < 0) throw StreamError("cannot connect to " + host + ":" + std::to_string(port) + ": " + problem, uri, false);
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return fd;
}

std::unique_ptr<ByteSource> openTcpSource(const StreamUri& uri, const ByteSourceOptions& options) {
  return std::make_unique<FdByteSource>(connectTcp(uri.host, uri.port, options.connectTimeoutS, uri.text));
}

std::unique_ptr<ByteSource> openByteSource(const StreamUri& uri, const ByteSourceOptions& options) {
  switch (uri.kind) {
    case StreamUri::Kind::File:
    case StreamUri::Kind::Stdin: return openFileSource(uri);
    case StreamUri::Kind::Tcp: return openTcpSource(uri, options);
    case StreamUri::Kind::Ntrip: return openNtripSource(uri, options);
    case StreamUri::Kind::Serial: return openSerialSource(uri);
  }
  throw StreamError("unknown stream kind", uri.text, true);
}

}  // namespace slipguard::io
