// End to end on loopback: RTKLIB's str2str as two NTRIP casters on 127.0.0.1 serving
// nagoya_static's rover and base as RTCM 3 (our `convert rinex-rtcm3`) at their real rate
// (str2str's time-tag pacing); `slipguard solve --mode window` on both mountpoints writes the
// same head solution as the window run of the RINEX files, and a client of its TCP output reads
// NMEA that gpsbabel parses.
#include "stream_test_support.h"

#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/io/pos_file.h"
#include "slipguard/io/solution_export.h"

#include <algorithm>
#include <future>
#include <map>
#include <sstream>
#include <thread>

namespace slipguard::test {
namespace {

constexpr int kEpochs = 30;         // 30 s of the 1 Hz session: bounded time
constexpr int kStartDelayMs = 2500;  // the solve connects to the casters before the first epoch

struct LoopbackCase {
  std::string dir, nagoya, roverRtcm, baseRtcm;
};

LoopbackCase prepare(const std::string& nagoya) {
  LoopbackCase c;
  c.dir = scratchDir();
  c.nagoya = nagoya;
  for (const std::string who : {"rover", "base"}) {
    const std::string cut = c.dir + "/" + who + ".rtcm3";
    EXPECT_EQ(nagoyaRtcm3(nagoya, c.dir, who, cut, kEpochs, kStartDelayMs), kEpochs);
    (who == "rover" ? c.roverRtcm : c.baseRtcm) = cut;
  }
  return c;
}

std::map<std::string, io::PosRecord> byTime(const std::string& path) {
  std::map<std::string, io::PosRecord> out;
  for (const auto& r : io::readPosFile(path)) out[r.time.toString(1)] = r;
  return out;
}

TEST(StreamLoopback, NtripCastersGiveTheFileSolutionAndNmeaOut) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  if (!haveStr2str()) GTEST_SKIP() << "RTKLIB str2str not on PATH (Debian package rtklib)";
  const LoopbackCase c = prepare(nagoya);
  const int roverPort = freeLoopbackPort(), basePort = freeLoopbackPort(), outPort = freeLoopbackPort();

  // The file run: the window mode on the RINEX files (its first kEpochs head solutions depend
  // on nothing later).
  writeFile(c.dir + "/file.yaml", "rover: " + nagoya + "/rover.obs\nbase: " + nagoya + "/base.obs\nnav: " + nagoya +
                                      "/base.nav\nbase_position: header\nmode: window\noutput_dir: file_out\n");
  ASSERT_EQ(runCommand(slipguardBinary() + " solve " + c.dir + "/file.yaml"), 0);

  // The casters: the rover's with a user and password, the base's open.
  ChildProcess roverCaster("exec str2str -in file://" + c.roverRtcm + "::T -out ntripc://test:secret@:" +
                           std::to_string(roverPort) + "/ROVER > " + c.dir + "/rover_caster.log 2>&1");
  ChildProcess baseCaster("exec str2str -in file://" + c.baseRtcm + "::T -out ntripc://:" + std::to_string(basePort) +
                          "/BASE > " + c.dir + "/base_caster.log 2>&1");
  ASSERT_TRUE(waitForListener(roverPort, 2.0) && waitForListener(basePort, 2.0)) << "str2str casters did not start";
  writeFile(c.dir + "/live.yaml", "rover: ntrip://test:secret@127.0.0.1:" + std::to_string(roverPort) +
                                      "/ROVER\nbase: ntrip1://127.0.0.1:" + std::to_string(basePort) +
                                      "/BASE\nnav: " + nagoya +
                                      "/base.nav\nbase_position: header\nmode: window\noutput_dir: live_out\n"
                                      "stream_timeout_s: 3\noutput: [tcp://127.0.0.1:" +
                                      std::to_string(outPort) + "]\n");
  ChildProcess solve("exec " + slipguardBinary() + " solve " + c.dir + "/live.yaml > " + c.dir + "/solve.out 2> " +
                     c.dir + "/solve.err");
  auto nmea = std::async(std::launch::async, [outPort] { return readTcpUntilClosed(outPort, 90.0); });
  const int code = solve.wait(90.0);
  ASSERT_EQ(code, 0) << readFile(c.dir + "/solve.err");
  const std::string sentences = nmea.get();

  const auto file = byTime(c.dir + "/file_out/solution.pos"), live = byTime(c.dir + "/live_out/solution.pos");
  ASSERT_EQ(live.size(), static_cast<std::size_t>(kEpochs)) << readFile(c.dir + "/solve.err");
  double worst = 0;
  int fixed = 0;
  for (const auto& [t, r] : live) {
    ASSERT_TRUE(file.count(t)) << t;
    worst = std::max(worst, (r.ecef - file.at(t).ecef).norm());
    EXPECT_EQ(r.quality, file.at(t).quality) << t;
    fixed += r.quality == 1;
  }
  std::cout << "live vs file: " << live.size() << " epochs, " << fixed << " fixed, largest difference " << 1e3 * worst
            << " mm\n";
  EXPECT_LT(worst, 1e-3);
  EXPECT_EQ(fixed, kEpochs);

  const std::string summary = readFile(c.dir + "/live_out/summary.json");
  EXPECT_EQ(jsonNumber(summary, "late_base_pairs"), 0) << summary;
  EXPECT_EQ(jsonNumber(summary, "bad_frames"), 0);
  std::cout << "latency median " << jsonNumber(summary, "median_ms") << " ms, p99 " << jsonNumber(summary, "p99_ms")
            << " ms\n";

  // NMEA out: every epoch's GGA and RMC with a right checksum, and gpsbabel reads them all.
  std::istringstream lines(sentences);
  int gga = 0, rmc = 0;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t star = line.find('*');
    ASSERT_NE(star, std::string::npos) << line;
    EXPECT_EQ(line.substr(star + 1), io::nmeaChecksum(line.substr(1, star - 1))) << line;
    gga += line.rfind("$GPGGA,", 0) == 0;
    rmc += line.rfind("$GPRMC,", 0) == 0;
  }
  // The client connects while the casters wait for their first epoch: it sees every epoch.
  EXPECT_EQ(gga, kEpochs);
  EXPECT_EQ(rmc, kEpochs);
  writeFile(c.dir + "/live.nmea", sentences);
  if (runCommand("command -v gpsbabel") == 0) {
    std::string csv;
    ASSERT_EQ(runCommand("gpsbabel -i nmea -f " + c.dir + "/live.nmea -o csv -F -", &csv), 0) << csv;
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), kEpochs) << csv;
  }
  // The solution's header names the streams, the password masked.
  const std::string pos = readFile(c.dir + "/live_out/solution.pos");
  EXPECT_NE(pos.find("inp file  : ntrip://test:***@127.0.0.1:"), std::string::npos) << pos.substr(0, 600);
  EXPECT_EQ(pos.find("secret"), std::string::npos);
  // Status lines on stderr: one per epoch, with the age of the base and the latency.
  const std::string status = readFile(c.dir + "/solve.err");
  EXPECT_NE(status.find("FIX"), std::string::npos) << status;
  EXPECT_NE(status.find(" age "), std::string::npos);
}

// The casters stopped for 10 s and started again with the session's later epochs: the solve
// reconnects, the gap is flagged (summary.json, a stream_gap warning), the fix comes back, and
// the run ends on its own (stream_timeout_s) in bounded time.
TEST(StreamLoopback, CastersStoppedTenSecondsAndRestarted) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  if (!haveStr2str()) GTEST_SKIP() << "RTKLIB str2str not on PATH (Debian package rtklib)";
  const std::string dir = scratchDir();
  const GpsTime first = gnss::RinexObsReader(nagoya + "/rover.obs").header().firstObservation;
  constexpr int kBefore = 12, kOutage = 10, kAfter = 15;
  for (const std::string who : {"rover", "base"}) {
    ASSERT_EQ(nagoyaRtcm3(nagoya, dir, who, dir + "/" + who + "_1.rtcm3", kBefore, 1500), kBefore);
    // After the outage: the epochs from kBefore + kOutage on, as the receivers went on meanwhile.
    ASSERT_EQ(nagoyaRtcm3(nagoya, dir, who, dir + "/" + who + "_2.rtcm3", kAfter, 0, kBefore + kOutage), kAfter);
  }
  const int roverPort = freeLoopbackPort(), basePort = freeLoopbackPort();
  const auto caster = [&](const std::string& who, int part, int port) {
    return std::make_unique<ChildProcess>("exec str2str -in file://" + dir + "/" + who + "_" + std::to_string(part) +
                                          ".rtcm3::T -out ntripc://:" + std::to_string(port) + "/" + who + " > " +
                                          dir + "/" + who + "_caster" + std::to_string(part) + ".log 2>&1");
  };
  auto rover = caster("rover", 1, roverPort), base = caster("base", 1, basePort);
  ASSERT_TRUE(waitForListener(roverPort, 2.0) && waitForListener(basePort, 2.0));
  writeFile(dir + "/live.yaml", "rover: ntrip://127.0.0.1:" + std::to_string(roverPort) + "/rover\nbase: ntrip://127.0.0.1:" +
                                    std::to_string(basePort) + "/base\nnav: " + nagoya +
                                    "/base.nav\nbase_position: header\nmode: window\noutput_dir: out\n"
                                    "stream_timeout_s: 20\n");
  ChildProcess solve("exec " + slipguardBinary() + " solve " + dir + "/live.yaml > " + dir + "/solve.out 2> " + dir +
                     "/solve.err");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500 + 1000 * kBefore + 500));
  rover.reset();  // killed: the connections drop
  base.reset();
  std::this_thread::sleep_for(std::chrono::seconds(kOutage));
  rover = caster("rover", 2, roverPort);
  base = caster("base", 2, basePort);
  const int code = solve.wait(90.0);
  ASSERT_EQ(code, 0) << readFile(dir + "/solve.err");

  const auto live = byTime(dir + "/out/solution.pos");
  const GpsTime restart = first + (kBefore + kOutage);
  int before = 0, after = 0, fixedAfter = 0;
  for (const auto& [t, r] : live) {
    (r.time < restart ? before : after) += 1;
    if (r.time >= restart) fixedAfter += r.quality == 1;
  }
  const std::string summary = readFile(dir + "/out/summary.json");
  std::cout << "before the outage " << before << " epochs, after " << after << " (" << fixedAfter << " fixed)\n"
            << summary << "\n";
  EXPECT_EQ(before, kBefore);
  // The reconnection's back-off (0.5 s doubling to 8 s) may miss the restart's first seconds.
  EXPECT_GE(after, 5);
  EXPECT_EQ(fixedAfter, after);
  EXPECT_GE(jsonNumber(summary, "connections_lost"), 1);
  EXPECT_GE(jsonNumber(summary, "gaps"), 1);
  EXPECT_GE(jsonNumber(summary, "stream_gap"), 1);
  EXPECT_GE(jsonNumber(summary, "longest_gap_s"), kOutage);
}

}  // namespace
}  // namespace slipguard::test
