// The sliding window's cost (issue 11's benchmark), as solve_bench times the batch:
//   (a) `slipguard solve --mode window` on ../shared/data/nagoya_static (G+E+C+J, L1+L2) and
//       sim_drive_a (G+E+C, L1+L2, GNSS-only) beside rnx2rtkp forward (the real-time filter) on the
//       same files, interleaved; per-epoch latency percentiles from summary.json (median, p99:
//       from the epoch's records read to its head solution written), throughput as the ratio of
//       the wall times, fix rates;
//   (b) memory: data/sim_drive.yaml stretched to 10 min and to --long-minutes (120) and simulated,
//       the window's peak resident set of both (flat: it must not grow with the session),
//       GNSS-only and with the simulated 4-IMU cluster at 100 Hz (the IMU read as it goes);
//       and sim_drive_a with its 4-IMU cluster at 100 Hz (the latency case);
//   (c) the same drive at 10 Hz GNSS (10 min) with a 2 s window: latency per epoch.
// Usage: window_bench [--repeats N (3)] [--long-minutes M (120)] [--timeout S (900)] [--work DIR]
// Environment: SLIPGUARD_SHARED_DATA, SLIPGUARD_BIN as for solve_bench.
#include "solve_bench_inputs.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using namespace slipguard::bench;

struct Context {
  BenchEnvironment env;
  int repeats = 3;
  int longMinutes = 120;
  double timeout = 900;
};

fs::path windowConfig(const Dataset& d, const Variant& v, const fs::path& dir, double windowS) {
  const fs::path yaml = dir / "window.yaml", out = dir / "out_window";
  writeSolveConfig(d, v, yaml, out);
  std::ofstream(yaml, std::ios::app) << "mode: window\nwindow_s: " << windowS << "\n";
  fs::remove_all(out);
  return yaml;
}

struct WindowRow {
  Timed sg, forward;
  double median = 0, p99 = 0, fixRate = 0, forwardFix = 0, epochs = 0;
};

void printRow(const std::string& name, const WindowRow& r, bool rtklib) {
  std::printf("  %-22s %6.0f epochs  latency median %6.2f ms  p99 %6.2f ms  window %7.2f s", name.c_str(), r.epochs,
              r.median, r.p99, r.sg.seconds);
  if (rtklib && r.forward.ok)
    std::printf("  rnx2rtkp forward %6.2f s  ratio %5.2f  fix %5.1f %% (forward %5.1f %%)", r.forward.seconds,
                r.sg.seconds / r.forward.seconds, 100 * r.fixRate, 100 * r.forwardFix);
  else
    std::printf("  fix %5.1f %%", 100 * r.fixRate);
  std::printf("  peak %6.1f MB\n", r.sg.maxRssMb);
}

WindowRow runDataset(const Context& c, const Dataset& d, bool withRtklib, const Variant& v = {}, double windowS = 10) {
  const fs::path dir = c.env.work / (d.name + v.suffix + "_w" + fmt(windowS, "%.0f"));
  fs::create_directories(dir);
  const fs::path yaml = windowConfig(d, v, dir, windowS), out = dir / "out_window";
  std::vector<std::function<RunResult(int)>> jobs{
      [&](int) { return runChild({c.env.slipguard, "solve", yaml.string()}, (dir / "window.log").string(), c.timeout); }};
  const fs::path conf = dir / "rtklib_forward.conf", pos = dir / "rtklib_forward.pos";
  if (withRtklib && c.env.haveRtklib) {
    writeRtklibConfig(conf, rtklibOverrides(d, "forward"));
    std::vector<std::string> args{"rnx2rtkp", "-k", conf.string(), "-o", pos.string(), d.rover.string(), d.base.string()};
    for (const auto& n : d.nav) args.push_back(n.string());
    jobs.push_back([args, dir, &c](int) { return runChild(args, (dir / "rtklib.log").string(), c.timeout); });
  }
  const auto timed = timeInterleaved(c.repeats, jobs);
  WindowRow r;
  r.sg = timed[0];
  if (timed.size() > 1) {
    r.forward = timed[1];
    r.forwardFix = posFixRate(pos);
  }
  const std::string summary = readText(out / "summary.json");
  r.median = jsonNumber(summary, "median_ms").value_or(NAN);
  r.p99 = jsonNumber(summary, "p99_ms").value_or(NAN);
  r.fixRate = jsonNumber(summary, "fix_rate").value_or(NAN);
  r.epochs = jsonNumber(summary, "epochs").value_or(NAN);
  return r;
}

/// data/sim_drive.yaml stretched to `minutes` (solve_bench's scaling scenario) at `rateHz` GNSS,
/// simulated once into work/NAME (kept between runs). `cluster`: with sim_drive.yaml's own board
/// (4 MPU6050 at 100 Hz) instead of the stretched scenario's single 10 Hz IMU.
std::optional<Dataset> simulated(const Context& c, int minutes, double rateHz, bool cluster = false) {
  const fs::path source = fs::path(SLIPGUARD_SOURCE_DIR) / "data" / "sim_drive.yaml";
  if (!fs::exists(source)) return std::nullopt;
  YAML::Node root = YAML::Load(stretchedScenario(source, minutes));
  root["gnss"]["rate_hz"] = rateHz;
  if (cluster) root["board"] = YAML::LoadFile(source.string())["board"];
  YAML::Emitter e;
  e << root;
  const std::string name =
      "sim_" + std::to_string(minutes) + "min_" + fmt(rateHz, "%.0f") + "hz" + (cluster ? "_cluster" : "");
  const fs::path dir = c.env.work / name, sim = dir / "sim", scenario = dir / "scenario.yaml";
  fs::create_directories(dir);
  const std::string text = std::string(e.c_str()) + "\n";
  if (readText(scenario) != text || !fs::exists(sim / "rover.obs")) {
    std::ofstream(scenario) << text;
    std::printf("  %s: slipguard simulate ...\n", name.c_str());
    const RunResult r = runChild({c.env.slipguard, "simulate", scenario.string(), "-o", sim.string()},
                                 (dir / "simulate.log").string(), c.timeout);
    if (!r.ok) {
      std::printf("  SKIP %s: simulate failed:\n%s\n", name.c_str(), tail(r.log).c_str());
      return std::nullopt;
    }
  }
  Dataset d;
  d.name = name;
  d.rover = sim / "rover.obs";
  d.base = sim / "base.obs";
  d.nav = {sim / "brdc.nav"};
  d.systems = "GEC";
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  Context c;
  fs::path work;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--repeats") c.repeats = std::max(1, std::atoi(next().c_str()));
    else if (a == "--long-minutes") c.longMinutes = std::max(10, std::atoi(next().c_str()));
    else if (a == "--timeout") c.timeout = std::atof(next().c_str());
    else if (a == "--work") work = next();
    else {
      std::fprintf(stderr, "usage: window_bench [--repeats N (3)] [--long-minutes M (120)] [--timeout S (900)] [--work DIR]\n");
      return 2;
    }
  }
  const auto env = benchEnvironment("window_bench", SLIPGUARD_BINARY, SLIPGUARD_SHARED_DATA_DIR, work);
  if (!env) return 1;
  c.env = *env;
  std::printf("  %d runs per measurement; one core (the solve is single-threaded)\n\n(a) window beside rnx2rtkp forward\n",
              c.repeats);
  for (const Dataset& d : {nagoyaDataset(c.env.data), simDriveDataset(c.env.data)}) {
    if (!fs::exists(d.rover)) {
      std::printf("  SKIP %s: %s not found\n", d.name.c_str(), d.rover.string().c_str());
      continue;
    }
    const WindowRow r = runDataset(c, d, true);
    printRow(d.name, r, c.env.haveRtklib);
    std::printf("RESULT window_%s_latency_median_ms %.3f\nRESULT window_%s_latency_p99_ms %.3f\n", d.name.c_str(),
                r.median, d.name.c_str(), r.p99);
    if (r.forward.ok) std::printf("RESULT window_%s_over_rnx2rtkp_forward %.3f\n", d.name.c_str(), r.sg.seconds / r.forward.seconds);
    // The latency case: G+E+C dual-frequency with the 4 MPU6050 at 100 Hz.
    const fs::path dir = d.rover.parent_path();
    if (d.name == "sim_drive_a" && fs::exists(dir / "imu.csv")) {
      const WindowRow i = runDataset(c, d, true, Variant{"+4imu", dir / "imu.csv", dir / "cluster.yaml", {}});
      printRow(d.name + "+4imu", i, c.env.haveRtklib);
      std::printf("RESULT window_sim_drive_a_4imu_latency_median_ms %.3f\nRESULT window_sim_drive_a_4imu_latency_p99_ms %.3f\n",
                  i.median, i.p99);
    }
    std::fflush(stdout);
  }

  std::printf("\n(b) memory: 10 min vs %d min of simulated 1 Hz drive (GNSS-only)\n", c.longMinutes);
  const auto shortRun = simulated(c, 10, 1.0), longRun = simulated(c, c.longMinutes, 1.0);
  if (shortRun && longRun) {
    Context once = c;
    once.repeats = 1;
    const WindowRow a = runDataset(once, *shortRun, true), b = runDataset(once, *longRun, true);
    printRow(shortRun->name, a, c.env.haveRtklib);
    printRow(longRun->name, b, c.env.haveRtklib);
    std::fflush(stdout);
    std::printf("  peak memory %d min / 10 min: %.3f (flat within 20 %%: %s)\n", c.longMinutes, b.sg.maxRssMb / a.sg.maxRssMb,
                b.sg.maxRssMb <= 1.2 * a.sg.maxRssMb ? "yes" : "NO");
    std::printf("RESULT window_peak_memory_ratio_%dmin_over_10min %.3f\n", c.longMinutes, b.sg.maxRssMb / a.sg.maxRssMb);
  }

  // The same with the IMU: the 4-IMU cluster at 100 Hz (2.9 M rows in 2 h), read as it goes.
  std::printf("\n(b) memory with the 4-IMU cluster at 100 Hz: 10 min vs %d min\n", c.longMinutes);
  const auto shortImu = simulated(c, 10, 1.0, true), longImu = simulated(c, c.longMinutes, 1.0, true);
  if (shortImu && longImu) {
    Context once = c;
    once.repeats = 1;
    const auto imuOf = [](const Dataset& d) {
      const fs::path s = d.rover.parent_path();
      return Variant{"+4imu", s / "imu.csv", s / "cluster.yaml", {}};
    };
    const WindowRow a = runDataset(once, *shortImu, false, imuOf(*shortImu));
    const WindowRow b = runDataset(once, *longImu, false, imuOf(*longImu));
    printRow(shortImu->name + "+4imu", a, false);
    printRow(longImu->name + "+4imu", b, false);
    const double ratio = b.sg.maxRssMb / a.sg.maxRssMb;
    std::printf("  peak memory with the IMU %d min / 10 min: %.3f (flat within 20 %%: %s)\n", c.longMinutes, ratio,
                ratio <= 1.2 ? "yes" : "NO");
    std::printf("RESULT window_peak_memory_ratio_imu_%dmin_over_10min %.3f\n", c.longMinutes, ratio);
    std::printf("RESULT window_peak_memory_imu_10min_mb %.1f\nRESULT window_peak_memory_imu_%dmin_mb %.1f\n", a.sg.maxRssMb,
                c.longMinutes, b.sg.maxRssMb);
  }

  std::printf("\n(c) 10 Hz GNSS (10 min simulated drive), window_s 2 (20 states, as 20 s at 1 Hz)\n");
  if (const auto fast = simulated(c, 10, 10.0)) {
    Context once = c;
    once.repeats = 1;
    const WindowRow r = runDataset(once, *fast, true, Variant{}, 2.0);
    printRow(fast->name, r, c.env.haveRtklib);
    std::printf("RESULT window_10hz_latency_median_ms %.3f\nRESULT window_10hz_latency_p99_ms %.3f\n", r.median, r.p99);
  }
  return 0;
}
