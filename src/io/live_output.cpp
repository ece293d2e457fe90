#include "slipguard/io/live_output.h"

#include "slipguard/core/error.h"
#include "slipguard/io/solution_export.h"
#include "slipguard/io/stream_uri.h"

#include <cerrno>
#include <cstring>
#include <sstream>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace slipguard::io {

TcpBroadcastServer::TcpBroadcastServer(const std::string& text) {
  const StreamUri uri = parseStreamUri(text);
  if (uri.kind != StreamUri::Kind::Tcp) throw Error("an output is tcp://[HOST]:PORT", text);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* list = nullptr;
  const int rc = ::getaddrinfo(uri.host.empty() ? nullptr : uri.host.c_str(), std::to_string(uri.port).c_str(), &hints, &list);
  if (rc != 0) throw Error(std::string("cannot resolve the address to listen on: ") + ::gai_strerror(rc), text);
  std::string problem;
  for (addrinfo* a = list; a && listener_ < 0; a = a->ai_next) {
    listener_ = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (listener_ < 0) continue;
    const int one = 1;
    ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(listener_, a->ai_addr, a->ai_addrlen) != 0 || ::listen(listener_, 16) != 0) {
      problem = std::strerror(errno);
      ::close(listener_);
      listener_ = -1;
    }
  }
  ::freeaddrinfo(list);
  if (listener_ < 0) throw Error("cannot listen: " + problem, text);
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  ::getsockname(listener_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                            : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
}

TcpBroadcastServer::~TcpBroadcastServer() {
  for (const int c : clients_) ::close(c);
  if (listener_ >= 0) ::close(listener_);
}

void TcpBroadcastServer::accept() {
  for (;;) {
    const int c = ::accept4(listener_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (c < 0) return;
    clients_.push_back(c);
  }
}

void TcpBroadcastServer::send(const std::string& text) {
  accept();
  for (std::size_t i = 0; i < clients_.size();) {
    const ssize_t n = ::send(clients_[i], text.data(), text.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(text.size())) {
      ++i;
      continue;
    }
    // Gone, or too slow to take a whole epoch: dropped (a partial line would corrupt its stream).
    ::close(clients_[i]);
    clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(i));
  }
}

LiveOutput::LiveOutput(const std::vector<std::string>& uris, const std::string& format) : nmea_(format != "pos") {
  for (const auto& u : uris) servers_.push_back(std::make_unique<TcpBroadcastServer>(u));
}

void LiveOutput::write(const PosRecord& record) {
  std::ostringstream out;
  if (nmea_) writeNmeaEpoch(out, record, previous_ ? &*previous_ : nullptr);
  else writePosRecord(out, record, PosFormat::LatLonHeight);
  previous_ = record;
  const std::string text = out.str();
  for (auto& s : servers_) s->send(text);
}

}  // namespace slipguard::io
