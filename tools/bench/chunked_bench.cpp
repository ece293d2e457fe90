// chunked_bench: peak memory and time of the chunked batch (issue 25) on a long static session,
// whole process (wait4: wall, CPU, ru_maxrss), against the whole batch and rnx2rtkp combined on
// the same files.
//   data/sim_static.yaml stretched to each of the hours asked (default 3 12; the IMU board cut to
//   1 IMU at 10 Hz as solve_bench does: the solves are GNSS-only), 1 Hz G+E+C, simulated once
//   into the work folder (kept: a rerun reuses it);
//   slipguard solve with each chunk_s asked (default 1800 s, the config's default; overlap 300 s),
//   the whole batch (chunk_s larger than the session; only up to --whole-max-hours, default 12:
//   it needs ~0.36 GB per hour) and rnx2rtkp combined (data/rtklib_rtk.conf, navsys G+E+C).
// Usage: chunked_bench [--hours 3,12,24] [--chunks 1800,3600] [--whole-max-hours H] [--work DIR]
// Targets (issue 25): a 24 h 1 Hz GNSS-only static session in <= 1 GB peak and <= rnx2rtkp
// combined's time.
#include "solve_bench_inputs.h"

#include <cstdio>
#include <cstring>
#include <sstream>

using namespace slipguard::bench;

namespace {

std::vector<double> numberList(const std::string& text) {
  std::vector<double> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) out.push_back(std::stod(item));
  return out;
}

struct Row {
  std::string what;
  Timed t;
  double fixRate = -1;
  std::size_t chunks = 0;
};

void print(double hours, const Row& r, double rtklibSeconds) {
  std::printf("  %5.1f h  %-22s %8.1f s wall %8.1f s CPU %8.1f MB peak", hours, r.what.c_str(), r.t.seconds,
              r.t.cpuSeconds, r.t.maxRssMb);
  if (r.fixRate >= 0) std::printf("  fix %5.1f %%", 100.0 * r.fixRate);
  if (r.chunks) std::printf("  %zu chunks", r.chunks);
  if (rtklibSeconds > 0 && r.t.ok) std::printf("  %.2fx rnx2rtkp combined's time", r.t.seconds / rtklibSeconds);
  if (!r.t.ok) std::printf("  FAILED (%s)", r.t.error.c_str());
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> hours{3, 12}, chunks{1800};
  double wholeMaxHours = 12;
  fs::path work;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--hours") hours = numberList(argv[i + 1]);
    else if (key == "--chunks") chunks = numberList(argv[i + 1]);
    else if (key == "--whole-max-hours") wholeMaxHours = std::stod(argv[i + 1]);
    else if (key == "--work") work = argv[i + 1];
    else {
      std::fprintf(stderr, "chunked_bench: unknown option %s\n", argv[i]);
      return 1;
    }
  }
  const auto env = benchEnvironment("chunked_bench", SLIPGUARD_BINARY, SLIPGUARD_SHARED_DATA_DIR, work);
  if (!env) return 1;
  const fs::path source = fs::path(SLIPGUARD_SOURCE_DIR) / "data" / "sim_static.yaml";
  for (const double h : hours) {
    const int minutes = static_cast<int>(std::lround(60 * h));
    const fs::path sim = env->work / ("static_" + std::to_string(minutes) + "min");
    if (!fs::exists(sim / "rover.obs")) {
      fs::create_directories(sim);
      { std::ofstream(sim / "scenario_stretched.yaml") << stretchedScenario(source, minutes); }
      const Timed s = timeRuns(1, [&](int) {
        return runChild({env->slipguard, "simulate", (sim / "scenario_stretched.yaml").string(), "-o", sim.string()},
                        (sim / "simulate.log").string(), 7200);
      });
      if (!s.ok) {
        std::fprintf(stderr, "chunked_bench: simulate failed: %s\n", s.error.c_str());
        return 1;
      }
      std::printf("  simulated %.1f h in %.1f s\n", h, s.seconds);
    }
    Dataset d;
    d.name = sim.filename().string();
    d.rover = sim / "rover.obs";
    d.base = sim / "base.obs";
    d.nav = {sim / "brdc.nav"};
    d.systems = "GEC";
    std::vector<Row> rows;
    auto solveWith = [&](const std::string& name, double chunkS) {
      const fs::path yaml = sim / ("solve_" + name + ".yaml"), out = sim / ("out_" + name);
      writeSolveConfig(d, Variant{}, yaml, out);
      { std::ofstream(yaml, std::ios::app) << "chunk_s: " << chunkS << "\n"; }
      Row r;
      r.what = name;
      r.t = timeRuns(1, [&](int) {
        return runChild({env->slipguard, "solve", yaml.string()}, (sim / ("solve_" + name + ".log")).string(), 7200);
      });
      const std::string summary = readText(out / "summary.json");
      r.fixRate = jsonNumber(summary, "fix_rate").value_or(-1);
      for (auto at = summary.find("\"index\""); at != std::string::npos; at = summary.find("\"index\"", at + 1)) ++r.chunks;
      rows.push_back(r);
    };
    for (const double c : chunks) solveWith("chunked_" + std::to_string(static_cast<int>(c)) + "s", c);
    if (h <= wholeMaxHours) solveWith("whole", 1e9);
    double rtklibSeconds = 0;
    if (env->haveRtklib) {
      const fs::path conf = sim / "rtklib_combined.conf", pos = sim / "rtklib_combined.pos";
      writeRtklibConfig(conf, rtklibOverrides(d, "combined"));
      Row r;
      r.what = "rnx2rtkp combined";
      r.t = timeRuns(1, [&](int) {
        return runChild({"rnx2rtkp", "-k", conf.string(), "-o", pos.string(), d.rover.string(), d.base.string(),
                         d.nav.front().string()},
                        (sim / "rtklib_combined.log").string(), 7200);
      });
      r.fixRate = r.t.ok ? posFixRate(pos) : -1;
      rtklibSeconds = r.t.ok ? r.t.seconds : 0;
      rows.push_back(r);
    }
    std::printf("static %.1f h at 1 Hz, G+E+C (%s):\n", h, sim.string().c_str());
    for (const auto& r : rows) print(h, r, rtklibSeconds);
    std::fflush(stdout);
  }
  return 0;
}
