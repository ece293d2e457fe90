#include "slipguard/io/stream_uri.h"

#include "slipguard/core/error.h"

#include <cctype>
#include <filesystem>

namespace slipguard::io {
namespace {

int number(const std::string& s, int lo, int hi, const std::string& what, const std::string& text) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
    throw Error("expected a " + what + " (a number), got '" + s + "'", text);
  const int v = std::stoi(s);
  if (v < lo || v > hi) throw Error(what + " " + s + " out of range " + std::to_string(lo) + ".." + std::to_string(hi), text);
  return v;
}

std::string percentDecoded(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// "HOST:PORT", "[::1]:PORT" or ":PORT" (HOST empty); `defaultPort` when the port is left out (0: required).
void hostPort(const std::string& s, int defaultPort, const std::string& text, StreamUri& uri) {
  const std::size_t colon = s.rfind(':');
  if (colon == std::string::npos) {
    if (defaultPort == 0) throw Error("expected HOST:PORT", text);
    uri.host = s;
    uri.port = defaultPort;
  } else {
    uri.host = s.substr(0, colon);
    uri.port = number(s.substr(colon + 1), 0, 65535, "port", text);  // 0: a server's free port
  }
  if (uri.host.size() > 1 && uri.host.front() == '[' && uri.host.back() == ']') uri.host = uri.host.substr(1, uri.host.size() - 2);
}

}  // namespace

bool isStreamUri(const std::string& text) {
  if (text == "-") return true;
  for (const char* scheme : {"tcp://", "ntrip://", "ntrip1://", "serial://", "file://"})
    if (text.rfind(scheme, 0) == 0) return true;
  return false;
}

StreamUri parseStreamUri(const std::string& text, const std::string& relativeTo) {
  StreamUri uri;
  uri.text = text;
  const std::size_t sep = text.find("://");
  const std::string scheme = sep == std::string::npos ? "" : text.substr(0, sep);
  const std::string rest = sep == std::string::npos ? text : text.substr(sep + 3);
  if (text == "-") {
    uri.kind = StreamUri::Kind::Stdin;
  } else if (sep == std::string::npos || scheme == "file") {
    if (rest.empty()) throw Error("empty file name", text);
    uri.kind = StreamUri::Kind::File;
    const std::filesystem::path p(rest);
    uri.path = p.is_relative() && !relativeTo.empty() ? (std::filesystem::path(relativeTo) / p).string() : rest;
  } else if (scheme == "tcp") {
    uri.kind = StreamUri::Kind::Tcp;
    hostPort(rest, 0, text, uri);
  } else if (scheme == "ntrip" || scheme == "ntrip1") {
    uri.kind = StreamUri::Kind::Ntrip;
    uri.ntripVersion = scheme == "ntrip1" ? 1 : 2;
    std::string s = rest;
    const std::size_t at = s.rfind('@');
    if (at != std::string::npos) {
      const std::string credentials = s.substr(0, at);
      s = s.substr(at + 1);
      const std::size_t colon = credentials.find(':');
      uri.user = percentDecoded(credentials.substr(0, colon));
      if (colon != std::string::npos) uri.password = percentDecoded(credentials.substr(colon + 1));
      uri.text = scheme + "://" + uri.user + (colon != std::string::npos ? ":***@" : "@") + s;
    }
    const std::size_t slash = s.find('/');
    if (slash == std::string::npos || slash + 1 >= s.size())
      throw Error("an NTRIP source needs a mountpoint: ntrip://[USER:PASSWORD@]HOST[:PORT]/MOUNT", uri.text);
    uri.mount = s.substr(slash + 1);
    hostPort(s.substr(0, slash), 2101, uri.text, uri);
    if (uri.host.empty()) throw Error("an NTRIP source needs a host", uri.text);
  } else if (scheme == "serial") {
    uri.kind = StreamUri::Kind::Serial;
    const std::size_t colon = rest.rfind(':');
    uri.path = colon == std::string::npos ? rest : rest.substr(0, colon);
    if (colon != std::string::npos) uri.baud = number(rest.substr(colon + 1), 50, 4000000, "baud rate", text);
    if (uri.path.empty()) throw Error("a serial source needs a device: serial:///dev/ttyUSB0:115200", text);
  } else {
    throw Error("unknown stream scheme '" + scheme + "://' (file, tcp, ntrip, ntrip1, serial, or - for stdin)", text);
  }
  return uri;
}

}  // namespace slipguard::io
