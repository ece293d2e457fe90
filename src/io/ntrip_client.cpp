// NTRIP client (RTCM 10410.1, NTRIP 2.0, and the NTRIP 1 request): GET /MOUNT with Basic
// authentication; the caster answers "ICY 200 OK" (NTRIP 1), "HTTP/1.x 200 OK" (NTRIP 2, the
// body possibly chunked), or with its source table / an HTTP error when the mountpoint or the
// credentials are wrong: those are fatal StreamErrors that quote the caster's answer.
#include "slipguard/io/byte_source.h"

#include <chrono>
#include <cstring>
#include <sstream>

#include <sys/socket.h>

namespace slipguard::io {
namespace {

using Clock = std::chrono::steady_clock;

std::string base64(const std::string& in) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < in.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

bool sendAll(int fd, const std::string& s) {
  std::size_t sent = 0;
  while (sent < s.size()) {
    const ssize_t n = ::send(fd, s.data() + sent, s.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The mountpoints of a source table ("STR;MOUNT;..." lines), for the error message.
std::string mountsOf(const std::string& table) {
  std::istringstream in(table);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("STR;", 0) == 0) {
      const std::size_t end = line.find(';', 4);
      out += (out.empty() ? "" : ", ") + line.substr(4, end == std::string::npos ? std::string::npos : end - 4);
    }
  return out.empty() ? "none listed" : out;
}

class NtripSource : public ByteSource {
 public:
  NtripSource(int fd, const ByteSourceOptions& options) : socket_(fd), options_(options), lastGga_(Clock::now()) {}

  // Sends the request and reads the caster's answer up to the first data bytes.
  void handshake(const StreamUri& uri) {
    std::string request = "GET /" + uri.mount + (uri.ntripVersion == 2 ? " HTTP/1.1\r\n" : " HTTP/1.0\r\n");
    request += "Host: " + uri.host + ":" + std::to_string(uri.port) + "\r\n";
    if (uri.ntripVersion == 2) request += "Ntrip-Version: Ntrip/2.0\r\n";
    request += "User-Agent: NTRIP slipguard/" SLIPGUARD_VERSION "\r\n";
    if (!uri.user.empty()) request += "Authorization: Basic " + base64(uri.user + ":" + uri.password) + "\r\n";
    request += "Connection: close\r\n\r\n";
    if (!sendAll(socket_.fd(), request)) throw StreamError("the caster closed the connection", uri.text, false);
    std::vector<std::uint8_t> head;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(options_.connectTimeoutS));
    std::size_t end = std::string::npos;
    bool icy = false;
    for (;;) {
      const std::string text(head.begin(), head.end());
      if (text.rfind("ICY 200", 0) == 0 && text.find("\r\n") != std::string::npos) {
        icy = true;
        end = text.find("\r\n") + 2;
        break;
      }
      end = text.find("\r\n\r\n");
      if (end != std::string::npos) {
        end += 4;
        break;
      }
      if (head.size() > 65536 || Clock::now() > deadline) break;
      const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
      if (socket_.read(head, 4096, left) == Status::Closed) break;
    }
    const std::string text(head.begin(), head.end());
    const std::string status = text.substr(0, text.find("\r\n"));
    if (icy) {
      pending_.assign(head.begin() + static_cast<std::ptrdiff_t>(end), head.end());
      return;
    }
    if (status.rfind("HTTP/1.", 0) == 0 && (status.find(" 401") != std::string::npos || status.find(" 403") != std::string::npos))
      throw StreamError("the caster refused the user or password for /" + uri.mount + ": '" + status + "'", uri.text, true);
    if (end == std::string::npos && text.rfind("SOURCETABLE", 0) != 0) {
      if (text.empty()) throw StreamError("the caster sent no answer to the request for /" + uri.mount, uri.text, false);
      throw StreamError("the caster's answer is not NTRIP: '" + status + "'", uri.text, false);
    }
    const std::string headers = lower(text.substr(0, end == std::string::npos ? text.size() : end));
    if (text.rfind("SOURCETABLE", 0) == 0 || headers.find("gnss/sourcetable") != std::string::npos)
      throw StreamError("the caster has no mountpoint '" + uri.mount + "': it answered '" + status +
                            "' with its source table (mountpoints: " + mountsOf(text) + ")",
                        uri.text, true);
    if (status.rfind("HTTP/1.", 0) != 0 || status.find(" 200") == std::string::npos)
      throw StreamError("the caster refused /" + uri.mount + ": '" + status + "'", uri.text, true);
    chunked_ = headers.find("transfer-encoding: chunked") != std::string::npos;
    const std::vector<std::uint8_t> body(head.begin() + static_cast<std::ptrdiff_t>(end), head.end());
    deliver(body);
  }

  Status read(std::vector<std::uint8_t>& out, std::size_t max, double timeoutS) override {
    sendGgaIfDue();
    if (!pending_.empty()) {
      out.insert(out.end(), pending_.begin(), pending_.end());
      pending_.clear();
      return Status::Data;
    }
    std::vector<std::uint8_t> raw;
    const Status s = socket_.read(raw, max, timeoutS);
    if (s != Status::Data) return s;
    deliver(raw);
    out.insert(out.end(), pending_.begin(), pending_.end());
    pending_.clear();
    return out.empty() ? Status::Timeout : Status::Data;
  }

 private:
  // The body's bytes to pending_, through the chunked transfer coding where the caster uses it
  // (RFC 7230 4.1: hex size CRLF, data CRLF; size 0 ends).
  void deliver(const std::vector<std::uint8_t>& bytes) {
    if (!chunked_) {
      pending_.insert(pending_.end(), bytes.begin(), bytes.end());
      return;
    }
    for (const std::uint8_t b : bytes) {
      if (chunkLeft_ > 0) {
        pending_.push_back(b);
        if (--chunkLeft_ == 0) skipCrlf_ = 2;
        continue;
      }
      if (skipCrlf_ > 0) {
        --skipCrlf_;
        continue;
      }
      if (b == '\n') {
        const std::size_t semicolon = sizeLine_.find(';');
        const std::string hex = sizeLine_.substr(0, semicolon);
        chunkLeft_ = hex.empty() ? 0 : std::strtoul(hex.c_str(), nullptr, 16);
        sizeLine_.clear();
      } else if (b != '\r') {
        sizeLine_ += static_cast<char>(b);
      }
    }
  }

  void sendGgaIfDue() {
    if (options_.ggaIntervalS <= 0 || !options_.gga) return;
    const auto now = Clock::now();
    if (sentGga_ && std::chrono::duration<double>(now - lastGga_).count() < options_.ggaIntervalS) return;
    const std::string sentence = options_.gga();
    if (sentence.empty()) return;
    sendAll(socket_.fd(), sentence + "\r\n");
    lastGga_ = now;
    sentGga_ = true;
  }

  FdByteSource socket_;
  ByteSourceOptions options_;
  std::vector<std::uint8_t> pending_;
  bool chunked_ = false;
  std::size_t chunkLeft_ = 0;
  int skipCrlf_ = 0;
  std::string sizeLine_;
  Clock::time_point lastGga_;
  bool sentGga_ = false;
};

}  // namespace

std::unique_ptr<ByteSource> ntripOverSocket(int fd, const StreamUri& uri, const ByteSourceOptions& options) {
  auto source = std::make_unique<NtripSource>(fd, options);
  source->handshake(uri);
  return source;
}

std::unique_ptr<ByteSource> openNtripSource(const StreamUri& uri, const ByteSourceOptions& options) {
  return ntripOverSocket(connectTcp(uri.host, uri.port, options.connectTimeoutS, uri.text), uri, options);
}

}  // namespace slipguard::io
