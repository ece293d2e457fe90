// Live-stream latency: RTKLIB str2str as two NTRIP casters on 127.0.0.1 replaying nagoya_static's
// rover and base as RTCM 3 at their real rate (as tests/cli/stream_loopback_test.cpp, longer),
// `slipguard solve --mode window` on both mountpoints with a TCP NMEA client, and the latency of
// each epoch from the later of its rover and base last byte in to its head line out (the
// solve's status lines), p50 / p99 / max over the epochs after the first two (the stream's
// header needs two epochs). Usage: stream_latency_bench [EPOCHS=120]
#include "cli/stream_test_support.h"

#include "slipguard/gnss/rinex_obs_reader.h"

#include <algorithm>
#include <cstdio>
#include <future>
#include <regex>
#include <sstream>

using namespace slipguard;
using namespace slipguard::test;

int main(int argc, char** argv) {
  const int epochs = argc > 1 ? std::atoi(argv[1]) : 120;
  const std::string nagoya = sharedData("nagoya_static");
  if (nagoya.empty() || !haveStr2str()) {
    std::printf("stream_latency_bench: needs ../shared/data/nagoya_static and str2str (rtklib)\n");
    return 0;
  }
  const std::string dir = (std::filesystem::temp_directory_path() / "slipguard_bench_stream_latency").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const std::string who : {"rover", "base"})
    if (nagoyaRtcm3(nagoya, dir, who, dir + "/" + who + ".rtcm3", epochs, 2500) != epochs) return 2;
  const int roverPort = freeLoopbackPort(), basePort = freeLoopbackPort(), outPort = freeLoopbackPort();
  ChildProcess rover("exec str2str -in file://" + dir + "/rover.rtcm3::T -out ntripc://:" + std::to_string(roverPort) +
                     "/ROVER > " + dir + "/rover_caster.log 2>&1");
  ChildProcess base("exec str2str -in file://" + dir + "/base.rtcm3::T -out ntripc://:" + std::to_string(basePort) +
                    "/BASE > " + dir + "/base_caster.log 2>&1");
  if (!waitForListener(roverPort, 2.0) || !waitForListener(basePort, 2.0)) return 2;
  writeFile(dir + "/live.yaml", "rover: ntrip://127.0.0.1:" + std::to_string(roverPort) + "/ROVER\nbase: ntrip://127.0.0.1:" +
                                    std::to_string(basePort) + "/BASE\nnav: " + nagoya +
                                    "/base.nav\nbase_position: header\nmode: window\noutput_dir: out\nstream_timeout_s: 3\n"
                                    "output: [tcp://127.0.0.1:" + std::to_string(outPort) + "]\n");
  ChildProcess solve("exec " + std::string(SLIPGUARD_BINARY) + " solve " + dir + "/live.yaml > " + dir +
                     "/solve.out 2> " + dir + "/solve.err");
  auto nmea = std::async(std::launch::async, [outPort, epochs] { return readTcpUntilClosed(outPort, epochs + 60.0); });
  if (solve.wait(epochs + 60.0) != 0) {
    std::printf("stream_latency_bench: the solve failed:\n%s\n", readFile(dir + "/solve.err").c_str());
    return 2;
  }
  const std::string sentences = nmea.get();
  std::vector<double> ms;
  std::istringstream err(readFile(dir + "/solve.err"));
  const std::regex line(R"(^\d{4}/\d\d/\d\d .* age +[-0-9.]+ s +([0-9.]+) ms$)");
  std::smatch m;
  for (std::string l; std::getline(err, l);)
    if (std::regex_match(l, m, line)) ms.push_back(std::stod(m[1]));
  if (ms.size() < 3) return 2;
  std::vector<double> steady(ms.begin() + 2, ms.end());
  std::sort(steady.begin(), steady.end());
  const auto pct = [&](double p) { return steady[static_cast<std::size_t>(p / 100.0 * (steady.size() - 1) + 0.5)]; };
  std::printf("stream_latency_bench: %zu epochs solved of %d (%zu NMEA sentences out); latency last byte in -> line "
              "out over epochs 3..: p50 %.2f ms, p99 %.2f ms, max %.2f ms; the first two epochs %.0f / %.0f ms "
              "(waiting for the second epoch: the stream's header)\n",
              ms.size(), epochs, static_cast<std::size_t>(std::count(sentences.begin(), sentences.end(), '\n')),
              pct(50), pct(99), steady.back(), ms[0], ms[1]);
  return 0;
}
