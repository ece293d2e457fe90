// Bad streams, each a clear error (exit 1, the cause named) or counted warnings, never a crash
// or a stall: a mountpoint the caster does not have, a wrong password (RTKLIB str2str as the
// caster on 127.0.0.1), random bytes, a CRC error every 100 messages and a truncated last
// message over TCP.
#include "stream_test_support.h"

#include "slipguard/gnss/rinex_obs_reader.h"

#include <future>
#include <random>

namespace slipguard::test {
namespace {

struct Fixture {
  std::string dir, nagoya, rover, base;  // rover/base: 30 epochs of RTCM 3
};

Fixture prepare(const std::string& nagoya) {
  Fixture f{scratchDir(), nagoya, "", ""};
  for (const std::string who : {"rover", "base"}) {
    (who == "rover" ? f.rover : f.base) = f.dir + "/" + who + ".rtcm3";
    EXPECT_EQ(nagoyaRtcm3(nagoya, f.dir, who, f.dir + "/" + who + ".rtcm3", 30, 1000), 30);
  }
  return f;
}

// A solve of `rover` (a URI) against the base's RTCM 3 file; its exit code, stderr in `err`.
int solveWith(const Fixture& f, const std::string& rover, std::string& err, const std::string& extra = "") {
  writeFile(f.dir + "/solve.yaml", "rover: " + rover + "\nbase: " + f.base + "\nnav: " + f.nagoya +
                                       "/base.nav\nbase_position: header\nmode: window\noutput_dir: out\n"
                                       "stream_timeout_s: 2\nstream_header_timeout_s: 10\n" + extra);
  ChildProcess solve("exec " + slipguardBinary() + " solve " + f.dir + "/solve.yaml > " + f.dir + "/solve.out 2> " +
                     f.dir + "/solve.err");
  const int code = solve.wait(60.0);
  err = readFile(f.dir + "/solve.err");
  return code;
}

TEST(StreamBadInput, CasterWithoutTheMountpointOrWithAnotherPassword) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  if (!haveStr2str()) GTEST_SKIP() << "RTKLIB str2str not on PATH (Debian package rtklib)";
  const Fixture f = prepare(nagoya);
  const int port = freeLoopbackPort();
  ChildProcess caster("exec str2str -in file://" + f.rover + "::T -out ntripc://test:secret@:" + std::to_string(port) +
                      "/ROVER > " + f.dir + "/caster.log 2>&1");
  ASSERT_TRUE(waitForListener(port, 2.0));
  const std::string at = "127.0.0.1:" + std::to_string(port);
  std::string err;
  EXPECT_EQ(solveWith(f, "ntrip://test:secret@" + at + "/NOPE", err), 1);
  EXPECT_NE(err.find("the caster has no mountpoint 'NOPE'"), std::string::npos) << err;
  EXPECT_NE(err.find("SOURCETABLE 200 OK"), std::string::npos) << err;
  EXPECT_NE(err.find("mountpoints: ROVER"), std::string::npos) << err;
  for (const std::string scheme : {"ntrip", "ntrip1"}) {
    EXPECT_EQ(solveWith(f, scheme + "://test:wrong@" + at + "/ROVER", err), 1);
    EXPECT_NE(err.find("the caster refused the user or password for /ROVER: 'HTTP/1.0 401 Unauthorized'"),
              std::string::npos)
        << err;
    EXPECT_EQ(err.find("wrong"), std::string::npos) << "the password is not printed: " << err;
  }
}

TEST(StreamBadInput, RandomBytesOverTcpAreAClearError) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  const Fixture f = prepare(nagoya);
  std::mt19937 random(26);
  std::string noise(100000, '\0');
  for (auto& c : noise) c = static_cast<char>(random() & 0xFF);
  int port = 0;
  const int listener = listenLoopback(port);
  auto server = std::async(std::launch::async, [&] { serveOnce(listener, noise); });
  std::string err;
  EXPECT_EQ(solveWith(f, "tcp://127.0.0.1:" + std::to_string(port), err), 1);
  EXPECT_NE(err.find("cannot tell the format of the stream"), std::string::npos) << err;
  ::shutdown(listener, SHUT_RDWR);
  ::close(listener);
}

// The rover's RTCM 3 over TCP with one byte of every 100th frame's payload changed.
TEST(StreamBadInput, CrcErrorEveryHundredMessagesAndATruncatedLastOne) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  const Fixture f = prepare(nagoya);
  std::string bytes = readFile(f.rover);
  int frames = 0, corrupted = 0;
  std::size_t last = 0;
  for (std::size_t at = 0; at + 6 <= bytes.size();) {
    const std::size_t length = ((static_cast<unsigned char>(bytes[at + 1]) & 0x03) << 8 | static_cast<unsigned char>(bytes[at + 2])) + 6;
    if (++frames % 100 == 0) {
      bytes[at + 10] = static_cast<char>(bytes[at + 10] ^ 0x5A);
      ++corrupted;
    }
    last = at;
    at += length;
  }
  bytes.resize(last + (bytes.size() - last) / 2);  // the last message cut in half
  ASSERT_EQ(corrupted, frames / 100);
  ASSERT_GE(corrupted, 1);
  int port = 0;
  const int listener = listenLoopback(port);
  auto server = std::async(std::launch::async, [&] { serveOnce(listener, bytes); });
  std::string err;
  ASSERT_EQ(solveWith(f, "tcp://127.0.0.1:" + std::to_string(port), err), 0) << err;
  const std::string summary = readFile(f.dir + "/out/summary.json");
  EXPECT_EQ(jsonNumber(summary, "bad_frames"), corrupted) << summary;
  // The lost frame's epoch is solved without that system's satellites; the cut message's epoch
  // is completed at the stream's end: every epoch is there.
  EXPECT_EQ(jsonNumber(summary, "epochs"), 30) << summary;
  EXPECT_GE(jsonNumber(summary, "rtcm3"), corrupted + 1) << summary;  // the CRC errors and the truncated frame
  std::cout << frames << " frames, " << corrupted << " with a CRC error\n";
  EXPECT_NE(err.find("RTCM 3 CRC error; frame skipped"), std::string::npos) << err;
  EXPECT_NE(err.find("truncated RTCM 3 frame"), std::string::npos) << err;
  ::close(listener);
}

}  // namespace
}  // namespace slipguard::test
