// The stream transports on their own, on 127.0.0.1 and a pseudo-terminal: URIs, an NTRIP 2
// exchange with a caster played by the test (request, Basic auth, chunked body, GGA upstream),
// a serial port, reconnection after a lost connection, the TCP output to several clients.
#include "slipguard/io/byte_source.h"
#include "slipguard/io/live_output.h"
#include "slipguard/io/reconnecting_source.h"
#include "slipguard/io/solution_export.h"
#include "slipguard/io/stream_uri.h"

#include "loopback_sockets.h"

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/time.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <future>
#include <string>
#include <thread>

namespace slipguard::io {
namespace {

using test::listenLoopback;


// Reads from `fd` until `until` is in the text or 5 s pass.
std::string readUntil(int fd, const std::string& until) {
  std::string text;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  char buf[1024];
  while (text.find(until) == std::string::npos && std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  return text;
}

std::string readAll(ByteSource& s, std::size_t want) {
  std::vector<std::uint8_t> out;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (out.size() < want && std::chrono::steady_clock::now() < end)
    if (s.read(out, 4096, 0.1) == ByteSource::Status::Closed) break;
  return std::string(out.begin(), out.end());
}

TEST(StreamUri, ParsesEveryKindAndNamesWhatIsWrong) {
  const StreamUri n = parseStreamUri("ntrip://us%40er:pa%3Ass@caster.example:2102/MOUNT1");
  EXPECT_EQ(n.kind, StreamUri::Kind::Ntrip);
  EXPECT_EQ(n.user, "us@er");
  EXPECT_EQ(n.password, "pa:ss");
  EXPECT_EQ(n.host, "caster.example");
  EXPECT_EQ(n.port, 2102);
  EXPECT_EQ(n.mount, "MOUNT1");
  EXPECT_EQ(n.ntripVersion, 2);
  EXPECT_EQ(n.text.find("pa"), std::string::npos) << "password masked: " << n.text;
  EXPECT_EQ(parseStreamUri("ntrip1://h/M").port, 2101);
  EXPECT_EQ(parseStreamUri("ntrip1://h/M").ntripVersion, 1);
  const StreamUri s = parseStreamUri("serial:///dev/ttyUSB0:921600");
  EXPECT_EQ(s.path, "/dev/ttyUSB0");
  EXPECT_EQ(s.baud, 921600);
  EXPECT_EQ(parseStreamUri("serial:///dev/ttyACM0").baud, 115200);
  const StreamUri t = parseStreamUri("tcp://127.0.0.1:5000");
  EXPECT_EQ(t.host, "127.0.0.1");
  EXPECT_EQ(t.port, 5000);
  EXPECT_EQ(parseStreamUri("tcp://:5000").host, "");
  EXPECT_EQ(parseStreamUri("tcp://[::1]:5000").host, "::1");
  EXPECT_EQ(parseStreamUri("-").kind, StreamUri::Kind::Stdin);
  EXPECT_EQ(parseStreamUri("file://rover.rtcm3", "/data").path, "/data/rover.rtcm3");
  EXPECT_EQ(parseStreamUri("/abs/rover.ubx", "/data").path, "/abs/rover.ubx");
  EXPECT_TRUE(isStreamUri("tcp://a:1"));
  EXPECT_FALSE(isStreamUri("rover.obs"));
  const auto message = [](const std::string& text) {
    try {
      parseStreamUri(text);
    } catch (const Error& e) {
      return e.message();
    }
    return std::string("no error");
  };
  EXPECT_NE(message("ntrip://host:2101").find("needs a mountpoint"), std::string::npos);
  EXPECT_NE(message("tcp://host").find("HOST:PORT"), std::string::npos);
  EXPECT_NE(message("tcp://host:70000").find("out of range"), std::string::npos);
  EXPECT_NE(message("udp://host:1").find("unknown stream scheme 'udp://'"), std::string::npos);
  EXPECT_NE(message("serial://:9600").find("needs a device"), std::string::npos);
  EXPECT_NE(message("serial:///dev/x:fast").find("baud rate"), std::string::npos);
}

// An NTRIP 2 caster played by the test: it checks the request, answers with a chunked body and
// waits for the client's GGA.
TEST(NtripClient, Ntrip2RequestChunkedBodyAndGgaUpstream) {
  int port = 0;
  const int listener = listenLoopback(port);
  const std::string payload("\xD3\x00\x13 RTCM bytes \r\n with CRLF and NUL insid", 41);
  auto caster = std::async(std::launch::async, [&] {
    const int c = ::accept(listener, nullptr, nullptr);
    if (c < 0) return std::make_pair(std::string(), std::string());
    const std::string request = readUntil(c, "\r\n\r\n");
    const std::string reply = std::string("HTTP/1.1 200 OK\r\nNtrip-Version: Ntrip/2.0\r\nTransfer-Encoding: chunked\r\n\r\n") +
                              "a\r\n" + payload.substr(0, 10) + "\r\n" + "1f;ext=1\r\n" + payload.substr(10) + "\r\n0\r\n\r\n";
    ::send(c, reply.data(), reply.size(), MSG_NOSIGNAL);
    const std::string gga = readUntil(c, "\r\n");
    ::close(c);
    return std::make_pair(request, gga);
  });
  ASSERT_EQ(payload.size(), 10u + 0x1f);
  StreamUri uri = parseStreamUri("ntrip://user:pass@127.0.0.1:" + std::to_string(port) + "/MOUNT");
  ByteSourceOptions options;
  options.ggaIntervalS = 1.0;
  options.gga = [] { return nmeaSentence("GPGGA,120000.000,3508.0824,N,13658.6543,E,4,20,,104.853,M,0.000,M,1.0,"); };
  auto source = openByteSource(uri, options);
  EXPECT_EQ(readAll(*source, payload.size()), payload);
  const auto [request, gga] = caster.get();
  EXPECT_EQ(request.rfind("GET /MOUNT HTTP/1.1\r\n", 0), 0u) << request;
  EXPECT_NE(request.find("Ntrip-Version: Ntrip/2.0\r\n"), std::string::npos) << request;
  EXPECT_NE(request.find("Authorization: Basic dXNlcjpwYXNz\r\n"), std::string::npos) << request;  // user:pass
  ASSERT_EQ(gga.rfind("$GPGGA,", 0), 0u) << gga;
  const std::size_t star = gga.find('*');
  EXPECT_EQ(gga.substr(star + 1, 2), nmeaChecksum(gga.substr(1, star - 1)));
  ::close(listener);
}

TEST(NtripClient, Ntrip1IcyReplyAndRefusals) {
  int port = 0;
  const int listener = listenLoopback(port);
  const std::vector<std::string> replies = {"ICY 200 OK\r\nDATA", "HTTP/1.1 401 Unauthorized\r\n\r\n",
                                            "SOURCETABLE 200 OK\r\nSTR;A;x\r\nSTR;B;y\r\nENDSOURCETABLE\r\n",
                                            "HTTP/1.1 503 Service Unavailable\r\n\r\n"};
  auto caster = std::async(std::launch::async, [&] {
    std::string firstRequest;
    for (const auto& reply : replies) {
      const int c = ::accept(listener, nullptr, nullptr);
      if (c < 0) break;
      const std::string request = readUntil(c, "\r\n\r\n");
      if (firstRequest.empty()) firstRequest = request;
      ::send(c, reply.data(), reply.size(), MSG_NOSIGNAL);
      ::close(c);
    }
    return firstRequest;
  });
  const StreamUri uri = parseStreamUri("ntrip1://127.0.0.1:" + std::to_string(port) + "/M");
  auto source = openByteSource(uri);
  EXPECT_EQ(readAll(*source, 4), "DATA");
  const auto refusal = [&]() -> std::pair<std::string, bool> {
    try {
      openByteSource(uri);
    } catch (const StreamError& e) {
      return {e.message(), e.fatal()};
    }
    return {"no error", false};
  };
  const auto unauthorized = refusal(), table = refusal(), unavailable = refusal();
  EXPECT_NE(unauthorized.first.find("refused the user or password"), std::string::npos) << unauthorized.first;
  EXPECT_TRUE(unauthorized.second);
  EXPECT_NE(table.first.find("no mountpoint 'M'"), std::string::npos) << table.first;
  EXPECT_NE(table.first.find("mountpoints: A, B"), std::string::npos) << table.first;
  EXPECT_TRUE(table.second);
  EXPECT_NE(unavailable.first.find("503"), std::string::npos) << unavailable.first;
  const std::string request = caster.get();
  EXPECT_EQ(request.rfind("GET /M HTTP/1.0\r\n", 0), 0u) << request;
  EXPECT_EQ(request.find("Ntrip-Version"), std::string::npos) << request;
  ::close(listener);
}

TEST(SerialSource, ReadsAPseudoTerminalAt115200) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string device = ::ptsname(master);
  auto source = openByteSource(parseStreamUri("serial://" + device + ":115200"));
  const std::string bytes("\xB5\x62\x02\x15 binary \x00\xFF\x0D\x0A", 14);
  ASSERT_EQ(::write(master, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  EXPECT_EQ(readAll(*source, bytes.size()), bytes);  // raw: no CR/LF translation, no echo
  ::close(master);
  try {
    openByteSource(parseStreamUri("serial://" + device + ":12345"));
    ADD_FAILURE() << "an unsupported rate was accepted";
  } catch (const StreamError& e) {
    EXPECT_NE(e.message().find("unsupported baud rate 12345"), std::string::npos);
  }
}

TEST(ReconnectingSource, OpensALostTcpStreamAgain) {
  int port = 0;
  const int listener = listenLoopback(port);
  auto server = std::async(std::launch::async, [&] {
    for (const std::string part : {"first;", "second"}) {
      const int c = ::accept(listener, nullptr, nullptr);
      if (c < 0) return;
      ::send(c, part.data(), part.size(), MSG_NOSIGNAL);
      ::close(c);
    }
  });
  ReconnectOptions r;
  r.firstDelayS = 0.05;
  ReconnectingSource source(parseStreamUri("tcp://127.0.0.1:" + std::to_string(port)), {}, r);
  std::vector<std::string> events;
  source.onEvent([&](const std::string& e) { events.push_back(e); });
  std::vector<std::uint8_t> out;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (out.size() < 12 && std::chrono::steady_clock::now() < end)
    EXPECT_NE(source.read(out, 100, 0.1), ByteSource::Status::Closed);
  server.get();
  EXPECT_EQ(std::string(out.begin(), out.end()), "first;second");
  EXPECT_EQ(source.connections(), 2u);
  EXPECT_GE(source.losses(), 1u);
  ASSERT_FALSE(events.empty());
  EXPECT_NE(events.front().find("connection closed; reconnecting"), std::string::npos) << events.front();
  ::close(listener);
}

TEST(TcpBroadcastServer, EveryClientGetsTheLinesFromItsConnectionOn) {
  TcpBroadcastServer server("tcp://127.0.0.1:0");
  ASSERT_GT(server.port(), 0);
  const auto client = [&] {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(server.port()));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    return fd;
  };
  const int a = client();
  server.send("one\n");
  const int b = client();
  server.send("two\n");
  EXPECT_EQ(server.clients(), 2u);
  EXPECT_EQ(readUntil(a, "two\n"), "one\ntwo\n");
  EXPECT_EQ(readUntil(b, "two\n"), "two\n");
  ::close(a);
  server.send("three\n");  // a's socket may take one more write before the reset shows
  server.send("four\n");
  EXPECT_EQ(server.clients(), 1u);
  EXPECT_EQ(readUntil(b, "four\n"), "three\nfour\n");
  ::close(b);
}

}  // namespace
}  // namespace slipguard::io
