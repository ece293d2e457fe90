// `slipguard solve` (batch smoother) speed and memory next to RTKLIB, in one run, on the same files:
//   1. slipguard solve on ../shared/data/nagoya_static (G,E,C,J, 2 frequencies, surveyed base LLH)
//      and ../shared/data/sim_drive_a (G,E,C, base from the header) three times over: GNSS-only,
//      with the 4-IMU cluster fused (imu.csv, cluster.yaml) and with IMU 0 alone (imu_select: [0]);
//      median of --repeats runs, fix rate, and summary.json's timings and solver stages (where the
//      time goes);
//   2. rnx2rtkp on the same files, forward and combined (forward+backward), with data/rtklib_rtk.conf
//      (kinematic, L1+L2, 15 deg, brdc iono, Saastamoinen) and the same systems (pos1-navsys from
//      them: 41 = G+E+C on sim_drive_a) and base position, median of --repeats runs, fix rates;
//      ratios slipguard / rnx2rtkp (target: <= 1 against combined). The runs of one data set are
//      interleaved (solve, solve, ..., forward, combined, then again) so a load change hits all;
//   3. peak memory (ru_maxrss of each child, from wait4) of both;
//   4. scaling: data/sim_drive.yaml stretched to 10, 30 and 60 min (the drive's segments, outages,
//      listed slips and random-slip window repeated every 300 s), simulated with `slipguard simulate`,
//      solved once each: time per epoch, the 60 min / 10 min ratio (~6 for linear growth), and
//      rnx2rtkp combined on the same files.
// Both programs are run as child processes and timed end to end (process start, reading, solving,
// writing); slipguard's own total from summary.json "timings" is printed beside it.
//
// Usage: solve_bench [--repeats N] [--scale-minutes 10,30,60 | --no-scale] [--timeout S] [--scale-timeout S]
//                    [--work DIR]
// A scaling solve that exceeds --scale-timeout (240 s) is killed and reported as ">240": the
// 60/10 ratio is then a lower bound. The simulations are kept in the work folder and reused.
// Environment: SLIPGUARD_SHARED_DATA (default: the configured ../shared/data),
//              SLIPGUARD_BIN (default: the slipguard built beside this bench).
#include "bench_process.h"
#include "solve_bench_inputs.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

using namespace slipguard::bench;

// ---------------------------------------------------------------------------------------------
// Results

struct Stage {
  std::string name;
  int iterations = 0;
  double seconds = 0;
};

struct Row {
  std::string name;
  std::size_t epochs = 0;
  double slipguardFix = -1, rtkFix = -1, rtkForwardFix = -1;
  Timed sg, rtkForward, rtkCombined;
  std::optional<double> sgInternal;  // summary.json timings.total_s (last run)
  // summary.json of the last run: timings (read_s, build_s, solve_s, fixing_s, covariance_s,
  // total_s), the solver stages, and for an IMU solve the IMUs fused and the re-integrations.
  std::vector<std::pair<std::string, double>> timings;
  std::vector<Stage> stages;
  std::string imusFused;
  int repreintegrated = -1;
  std::string note;
};

/// The timings, solver stages and IMU block of a summary.json into `row`.
void readSummary(const std::string& summary, Row& row) {
  const auto timings = summary.find("\"timings\"");
  if (timings != std::string::npos) {
    const std::string t = summary.substr(timings, summary.find('}', timings) - timings);
    row.sgInternal = jsonNumber(t, "total_s");
    row.timings.clear();
    for (const char* key : {"read_s", "build_s", "solve_s", "fixing_s", "covariance_s", "total_s"})
      if (auto v = jsonNumber(t, key)) row.timings.emplace_back(key, *v);
  }
  if (auto e = jsonNumber(summary, "epochs")) row.epochs = static_cast<std::size_t>(*e);
  if (auto f = jsonNumber(summary, "fix_rate")) row.slipguardFix = *f;
  row.stages.clear();
  const auto solver = summary.find("\"solver\"");
  if (solver != std::string::npos) {
    const std::string list = summary.substr(solver, summary.find(']', solver) - solver);
    for (std::size_t at = list.find('{'); at != std::string::npos; at = list.find('{', at + 1)) {
      const std::string one = list.substr(at, list.find('}', at) - at);
      Stage st;
      st.name = jsonString(one, "stage");
      st.iterations = static_cast<int>(jsonNumber(one, "iterations").value_or(0));
      st.seconds = jsonNumber(one, "seconds").value_or(0);
      row.stages.push_back(st);
    }
  }
  const auto imu = summary.find("\"imu\"");
  if (imu != std::string::npos) {
    const std::string block = summary.substr(imu);
    row.imusFused = jsonString(block, "imus_fused");
    row.repreintegrated = static_cast<int>(jsonNumber(block, "repreintegrated").value_or(-1));
  }
}

std::vector<std::pair<std::string, std::string>> results;  // RESULT lines, in order
void result(const std::string& name, double v, const char* fmt = "%.4g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  results.emplace_back(name, buf);
}

struct Context {
  std::string slipguard;
  bool haveRtklib = false;
  int repeats = 3;
  double timeout = 600;       // per child process
  double scaleTimeout = 240;  // per slipguard solve of the scaling runs (keeps the bench near 10 min)
  fs::path work;
};

/// Every variant of `d` solved by slipguard, and rnx2rtkp forward (if `withForward`) and combined on
/// the same files, the runs interleaved (variant 1, 2, ..., forward, combined; then again) so that
/// the ratios of one data set compare runs made under the same load. One row per variant, each
/// with the same RTKLIB timings.
std::vector<Row> benchDataset(const Context& c, const Dataset& d, int repeats, bool withForward, double solveTimeout) {
  const fs::path dir = c.work / d.name;
  fs::create_directories(dir);
  std::vector<Row> rows(d.variants.size());
  std::vector<std::function<RunResult(int)>> jobs;
  std::vector<fs::path> outs;
  for (std::size_t i = 0; i < d.variants.size(); ++i) {
    const Variant& v = d.variants[i];
    rows[i].name = d.name + v.suffix;
    const std::string tag = v.suffix.empty() ? "gnss" : v.suffix.substr(1);
    const fs::path yaml = dir / ("solve_" + tag + ".yaml"), out = dir / ("slipguard_out_" + tag);
    writeSolveConfig(d, v, yaml, out);
    fs::remove_all(out);  // no stale summary.json from an earlier run
    outs.push_back(out);
    const std::string log = (dir / ("slipguard_" + tag + ".log")).string();
    jobs.push_back([&c, yaml, log, solveTimeout](int) { return runChild({c.slipguard, "solve", yaml.string()}, log, solveTimeout); });
  }
  std::vector<std::string> soltypes;
  if (c.haveRtklib) {
    if (withForward) soltypes.push_back("forward");
    soltypes.push_back("combined");
  }
  for (const std::string& soltype : soltypes) {
    const fs::path conf = dir / ("rtklib_" + soltype + ".conf"), pos = dir / ("rtklib_" + soltype + ".pos");
    writeRtklibConfig(conf, rtklibOverrides(d, soltype));
    std::vector<std::string> args{"rnx2rtkp", "-k", conf.string(), "-o", pos.string(), d.rover.string(), d.base.string()};
    for (const auto& n : d.nav) args.push_back(n.string());
    const std::string log = (dir / ("rtklib_" + soltype + ".log")).string();
    const double timeout = c.timeout;
    jobs.push_back([args, log, timeout](int) { return runChild(args, log, timeout); });
  }
  std::printf("  %s: %zu slipguard solve(s)%s, interleaved x%d ...\n", d.name.c_str(), d.variants.size(),
              soltypes.empty() ? "" : soltypes.size() == 2 ? " + rnx2rtkp forward and combined" : " + rnx2rtkp combined",
              repeats);
  std::fflush(stdout);
  const std::vector<Timed> timed = timeInterleaved(repeats, jobs);

  Timed forward, combined;
  double forwardFix = -1, combinedFix = -1;
  for (std::size_t s = 0; s < soltypes.size(); ++s) {
    const Timed& t = timed[d.variants.size() + s];
    const fs::path pos = dir / ("rtklib_" + soltypes[s] + ".pos");
    std::printf("    rnx2rtkp %-8s -> ", soltypes[s].c_str());
    if (t.ok) std::printf("%.2f s (min %.2f, max %.2f; CPU %.2f s), peak %.1f MB, fixed %.1f %%\n", t.seconds, t.minSeconds,
                          t.maxSeconds, t.cpuSeconds, t.maxRssMb, 100 * posFixRate(pos));
    else std::printf("%s\n", t.error.c_str());
    (soltypes[s] == "forward" ? forward : combined) = t;
    if (t.ok) (soltypes[s] == "forward" ? forwardFix : combinedFix) = posFixRate(pos);
  }
  for (std::size_t i = 0; i < d.variants.size(); ++i) {
    Row& row = rows[i];
    row.sg = timed[i];
    row.rtkForward = forward;
    row.rtkCombined = combined;
    row.rtkForwardFix = forwardFix;
    row.rtkFix = combinedFix;
    std::printf("    %-20s -> ", row.name.c_str());
    if (row.sg.ok) {
      readSummary(readText(outs[i] / "summary.json"), row);
      std::printf("%.2f s (min %.2f, max %.2f; CPU %.2f s; summary.json total_s %.2f), %zu epochs, fixed %.1f %%, peak %.1f MB\n",
                  row.sg.seconds, row.sg.minSeconds, row.sg.maxSeconds, row.sg.cpuSeconds, row.sgInternal.value_or(0), row.epochs,
                  100 * row.slipguardFix, row.sg.maxRssMb);
    } else {
      std::printf("%s%s\n", row.sg.error.c_str(), row.sg.timedOut ? (" after " + fmt(row.sg.seconds, "%.0f") + " s").c_str() : "");
    }
  }
  return rows;
}

// ---------------------------------------------------------------------------------------------
// Scaling scenarios

std::string fmtTimed(const Timed& t, bool available, const char* f = "%.2f") {
  if (!available) return "-";
  if (t.timedOut) return ">" + fmt(t.seconds, "%.0f");
  if (!t.ok) return t.error.empty() ? "-" : "FAIL";
  return fmt(t.seconds, f);
}

}  // namespace

int main(int argc, char** argv) {
  Context c;
  std::vector<int> scaleMinutes{10, 30, 60};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "solve_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--repeats") c.repeats = std::max(1, std::atoi(value().c_str()));
    else if (a == "--timeout") c.timeout = std::atof(value().c_str());
    else if (a == "--scale-timeout") c.scaleTimeout = std::atof(value().c_str());
    else if (a == "--work") c.work = value();
    else if (a == "--no-scale") scaleMinutes.clear();
    else if (a == "--scale-minutes") {
      scaleMinutes.clear();
      std::stringstream s(value());
      std::string item;
      while (std::getline(s, item, ',')) if (std::atoi(item.c_str()) > 0) scaleMinutes.push_back(std::atoi(item.c_str()));
    } else {
      std::fprintf(stderr,
                   "usage: solve_bench [--repeats N (3)] [--scale-minutes 10,30,60 | --no-scale] [--timeout S (600)] "
                   "[--scale-timeout S (240)] [--work DIR]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  const auto environment = benchEnvironment("solve_bench", SLIPGUARD_BINARY, SLIPGUARD_SHARED_DATA_DIR, c.work);
  if (!environment) return 2;
  const std::string data = environment->data;
  c.slipguard = environment->slipguard;
  c.work = environment->work;
  c.haveRtklib = environment->haveRtklib;
  const auto benchStart = Clock::now();
  std::printf("  %d runs per measurement\n", c.repeats);

  std::vector<Row> rows;
  std::vector<Dataset> datasets;
  {
    datasets.push_back(nagoyaDataset(data));
    Dataset s = simDriveDataset(data);
    const fs::path e = fs::path(data) / s.name;
    // GNSS-only, the 4-IMU cluster fused, IMU 0 alone: the same files, beside the same RTKLIB runs.
    if (fs::exists(e / "imu.csv") && fs::exists(e / "cluster.yaml")) {
      s.variants.push_back(Variant{"+4imu", e / "imu.csv", e / "cluster.yaml", {}});
      s.variants.push_back(Variant{"+imu0", e / "imu.csv", e / "cluster.yaml", {0}});
    } else {
      std::printf("  SKIP sim_drive_a IMU rows: %s has no imu.csv / cluster.yaml\n", e.string().c_str());
    }
    datasets.push_back(s);
  }
  for (const auto& d : datasets) {
    bool present = fs::exists(d.rover) && fs::exists(d.base);
    for (const auto& n : d.nav) present = present && fs::exists(n);
    if (!present) {
      std::printf("  SKIP %s: %s/%s not found (../shared/data absent?)\n", d.name.c_str(), data.c_str(), d.name.c_str());
      Row r;
      r.name = d.name;
      r.note = "skipped: data absent";
      rows.push_back(r);
      continue;
    }
    for (auto& r : benchDataset(c, d, c.repeats, true, c.timeout)) rows.push_back(std::move(r));
  }

  // Scaling on simulated drives.
  struct ScaleRow {
    int minutes = 0;
    Row row;
    double simSeconds = -1;  // -1: reused from an earlier run
  };
  std::vector<ScaleRow> scale;
  const fs::path scenarioSource = fs::path(SLIPGUARD_SOURCE_DIR) / "data" / "sim_drive.yaml";
  if (!scaleMinutes.empty() && !fs::exists(scenarioSource))
    std::printf("  SKIP scaling: %s not found\n", scenarioSource.string().c_str());
  else
    for (int minutes : scaleMinutes) {
      ScaleRow s;
      s.minutes = minutes;
      s.row.name = "sim_" + std::to_string(minutes) + "min";
      const fs::path dir = c.work / s.row.name, simDir = dir / "sim";
      fs::create_directories(dir);
      const std::string text = stretchedScenario(scenarioSource, minutes);
      const fs::path scenario = dir / "scenario.yaml", stamp = simDir / "solve_bench.stamp";
      const std::string hash = std::to_string(std::hash<std::string>{}(text + c.slipguard));
      if (readText(stamp) == hash && fs::exists(simDir / "rover.obs") && fs::exists(simDir / "brdc.nav")) {
        std::printf("  %s: reusing the simulation in %s\n", s.row.name.c_str(), simDir.string().c_str());
      } else {
        std::ofstream(scenario) << text;
        std::printf("  %s: slipguard simulate ...\n", s.row.name.c_str());
        std::fflush(stdout);
        const RunResult r =
            runChild({c.slipguard, "simulate", scenario.string(), "-o", simDir.string()}, (dir / "simulate.log").string(), c.timeout);
        if (!r.ok) {
          std::printf("  SKIP %s: simulate failed (%s); end of %s:\n%s\n", s.row.name.c_str(),
                      r.timedOut ? "timed out" : ("exit " + std::to_string(r.exitCode)).c_str(), r.log.c_str(), tail(r.log).c_str());
          s.row.note = "simulate failed";
          scale.push_back(s);
          continue;
        }
        s.simSeconds = r.wallSeconds;
        std::ofstream(stamp) << hash;
      }
      Dataset d;
      d.name = s.row.name;
      d.rover = simDir / "rover.obs";
      d.base = simDir / "base.obs";
      d.nav = {simDir / "brdc.nav"};
      d.systems = "GEC";
      s.row = benchDataset(c, d, 1, false, c.scaleTimeout).front();
      scale.push_back(s);
    }

  // ---- the table
  const bool rt = c.haveRtklib;
  std::printf("\n%-18s %6s | %7s %7s %8s %7s %6s | %7s %8s %7s %7s %7s | %6s %7s %8s\n", "dataset", "epochs", "sg_s",
              "sg_cpu", "sg_int_s", "sg_MB", "sg_fix", "rtk_fwd", "rtk_comb", "rtk_MB", "fwd_fix", "cmb_fix", "sg/fwd", "sg/comb",
              "cpu/comb");
  std::printf("%s\n", std::string(140, '-').c_str());
  auto printRow = [&](const Row& r) {
    if (!r.note.empty()) {
      std::printf("%-18s %s\n", r.name.c_str(), r.note.c_str());
      return;
    }
    const double rtkMb = std::max(r.rtkForward.maxRssMb, r.rtkCombined.maxRssMb);
    auto ratio = [&](const Timed& rtk) -> std::string {
      if (!rtk.ok || !(r.sg.ok || r.sg.timedOut)) return "-";
      return (r.sg.timedOut ? ">" : "") + fmt(r.sg.seconds / rtk.seconds);
    };
    std::printf("%-18s %6s | %7s %7s %8s %7s %6s | %7s %8s %7s %7s %7s | %6s %7s %8s\n", r.name.c_str(),
                r.epochs ? std::to_string(r.epochs).c_str() : "-", fmtTimed(r.sg, true).c_str(),
                r.sg.ok ? fmt(r.sg.cpuSeconds).c_str() : "-", r.sgInternal ? fmt(*r.sgInternal).c_str() : "-",
                r.sg.ok ? fmt(r.sg.maxRssMb, "%.1f").c_str() : "-",
                r.slipguardFix >= 0 ? fmt(100 * r.slipguardFix, "%.1f%%").c_str() : "-",
                fmtTimed(r.rtkForward, rt && r.rtkForward.runs).c_str(), fmtTimed(r.rtkCombined, rt).c_str(),
                rt && r.rtkCombined.ok ? fmt(rtkMb, "%.1f").c_str() : "-",
                r.rtkForwardFix >= 0 ? fmt(100 * r.rtkForwardFix, "%.1f%%").c_str() : "-",
                r.rtkFix >= 0 ? fmt(100 * r.rtkFix, "%.1f%%").c_str() : "-",
                ratio(r.rtkForward).c_str(), ratio(r.rtkCombined).c_str(),
                r.sg.ok && r.rtkCombined.ok ? fmt(r.sg.cpuSeconds / r.rtkCombined.cpuSeconds).c_str() : "-");
    const std::string p = r.name + ".";
    if (r.sg.timedOut) {
      result(p + "slipguard_killed_after_s", r.sg.seconds, "%.0f");
      result(p + "slipguard_maxrss_at_kill_mb", r.sg.maxRssMb, "%.1f");
    }
    if (r.sg.ok) {
      result(p + "epochs", static_cast<double>(r.epochs), "%.0f");
      result(p + "slipguard_s", r.sg.seconds);
      result(p + "slipguard_cpu_s", r.sg.cpuSeconds);
      result(p + "slipguard_min_s", r.sg.minSeconds);
      result(p + "slipguard_max_s", r.sg.maxSeconds);
      if (r.sgInternal) result(p + "slipguard_internal_total_s", *r.sgInternal);
      result(p + "slipguard_maxrss_mb", r.sg.maxRssMb, "%.1f");
      if (r.epochs) result(p + "slipguard_ms_per_epoch", 1000 * r.sg.seconds / r.epochs);
      if (r.epochs) result(p + "slipguard_epochs_per_s", r.epochs / r.sg.seconds);
      if (r.slipguardFix >= 0) result(p + "slipguard_fix_rate", r.slipguardFix);
      for (const auto& [key, v] : r.timings) result(p + "slipguard_timing_" + key, v);
      for (const auto& st : r.stages) {
        result(p + "slipguard_stage_" + st.name + "_s", st.seconds);
        result(p + "slipguard_stage_" + st.name + "_iterations", st.iterations, "%.0f");
      }
      if (r.repreintegrated >= 0) result(p + "slipguard_imu_repreintegrated", r.repreintegrated, "%.0f");
    }
    if (r.rtkForward.ok) {
      result(p + "rtklib_forward_s", r.rtkForward.seconds);
      result(p + "rtklib_forward_cpu_s", r.rtkForward.cpuSeconds);
      if (r.rtkForwardFix >= 0) result(p + "rtklib_forward_fix_rate", r.rtkForwardFix);
      result(p + "rtklib_forward_maxrss_mb", r.rtkForward.maxRssMb, "%.1f");
      if (r.sg.ok) result(p + "ratio_slipguard_over_rtklib_forward", r.sg.seconds / r.rtkForward.seconds);
      if (r.sg.ok) result(p + "cpu_ratio_slipguard_over_rtklib_forward", r.sg.cpuSeconds / r.rtkForward.cpuSeconds);
    }
    if (r.rtkCombined.ok) {
      result(p + "rtklib_combined_s", r.rtkCombined.seconds);
      result(p + "rtklib_combined_cpu_s", r.rtkCombined.cpuSeconds);
      if (r.epochs) result(p + "rtklib_combined_epochs_per_s", r.epochs / r.rtkCombined.seconds);
      result(p + "rtklib_combined_maxrss_mb", r.rtkCombined.maxRssMb, "%.1f");
      if (r.rtkFix >= 0) result(p + "rtklib_combined_fix_rate", r.rtkFix);
      if (r.sg.ok) result(p + "ratio_slipguard_over_rtklib_combined", r.sg.seconds / r.rtkCombined.seconds);
      if (r.sg.ok) result(p + "cpu_ratio_slipguard_over_rtklib_combined", r.sg.cpuSeconds / r.rtkCombined.cpuSeconds);
    }
  };
  for (const auto& r : rows) printRow(r);

  // Where each solve's time goes (summary.json of its last run; that run's wall time - total_s is
  // the process start and the writing of the outputs, which total_s does not include).
  std::printf("\nslipguard time by stage (s, last run; solve_s holds the solver stages, the fixing and the covariance):\n");
  std::printf("%-18s %7s %7s %7s %8s %8s %7s %7s | solver stages (iterations)\n", "dataset", "read_s", "build_s", "solve_s",
              "fixing_s", "covar_s", "total_s", "wall-t");
  for (const auto& r : rows) {
    if (r.timings.empty()) continue;
    auto get = [&](const char* key) {
      for (const auto& [k, v] : r.timings) if (k == key) return fmt(v, "%.3f");
      return std::string("-");
    };
    std::string stages;
    for (const auto& st : r.stages) stages += " " + st.name + " " + fmt(st.seconds, "%.3f") + " (" + std::to_string(st.iterations) + ")";
    if (r.repreintegrated >= 0) stages += "; IMUs " + r.imusFused + ", " + std::to_string(r.repreintegrated) + " re-integrated";
    std::printf("%-18s %7s %7s %7s %8s %8s %7s %7s |%s\n", r.name.c_str(), get("read_s").c_str(), get("build_s").c_str(),
                get("solve_s").c_str(), get("fixing_s").c_str(), get("covariance_s").c_str(), get("total_s").c_str(),
                r.sgInternal ? fmt(r.sg.lastSeconds - *r.sgInternal, "%.3f").c_str() : "-", stages.c_str());
  }
  if (!scale.empty()) {
    std::printf("%s\n", std::string(120, '-').c_str());
    for (const auto& s : scale) printRow(s.row);
    std::printf("\nscaling (one run each; slipguard end to end):\n");
    for (const auto& s : scale) {
      const std::string sim = s.simSeconds < 0 ? "reused" : fmt(s.simSeconds) + " s";
      const std::string rtk = s.row.rtkCombined.ok ? "  rnx2rtkp combined " + fmt(s.row.rtkCombined.seconds) + " s" : "";
      if (s.row.sg.ok && s.row.epochs)
        std::printf("  %3d min: %6zu epochs  %8.2f s  %7.2f ms/epoch  (simulate %s)%s\n", s.minutes, s.row.epochs,
                    s.row.sg.seconds, 1000 * s.row.sg.seconds / s.row.epochs, sim.c_str(), rtk.c_str());
      else if (s.row.sg.timedOut)
        std::printf("  %3d min: killed after %.0f s (--scale-timeout)  (simulate %s)%s\n", s.minutes, s.row.sg.seconds,
                    sim.c_str(), rtk.c_str());
      else
        std::printf("  %3d min: no result (%s)\n", s.minutes, s.row.note.empty() ? s.row.sg.error.c_str() : s.row.note.c_str());
    }
    const ScaleRow* s10 = nullptr;
    const ScaleRow* s60 = nullptr;
    for (const auto& s : scale) {
      if (s.row.sg.ok && (!s10 || s.minutes < s10->minutes)) s10 = &s;
      if ((s.row.sg.ok || s.row.sg.timedOut) && (!s60 || s.minutes > s60->minutes)) s60 = &s;
    }
    if (s10 && s60 && s60 != s10) {
      const double ratio = s60->row.sg.seconds / s10->row.sg.seconds;
      const double linear = static_cast<double>(s60->minutes) / s10->minutes;
      const std::string key = "scaling.ratio_" + std::to_string(s60->minutes) + "min_over_" + std::to_string(s10->minutes) + "min";
      std::printf("  time %d min / %d min: %s%.2f (linear growth: %.0f)\n", s60->minutes, s10->minutes,
                  s60->row.sg.timedOut ? "more than " : "", ratio, linear);
      result(key + (s60->row.sg.timedOut ? "_lower_bound" : ""), ratio);
      result("scaling.ratio_linear_expected", linear, "%.0f");
      if (s60->row.rtkCombined.ok && s10->row.rtkCombined.ok)
        result("scaling.rtklib_combined_ratio_" + std::to_string(s60->minutes) + "min_over_" + std::to_string(s10->minutes) +
                   "min",
               s60->row.rtkCombined.seconds / s10->row.rtkCombined.seconds);
    }
  }
  std::printf("\ncolumns: sg_s = slipguard solve wall time (median of %d interleaved runs; 1 run for sim_*min), sg_int_s = "
              "its summary.json timings.total_s, sg_cpu its CPU time (user + system, all threads; cpu/comb the CPU-time ratio, "
              "steadier than wall time on a loaded machine), *_MB = peak RSS of the child (wait4 ru_maxrss), rtk_fwd / rtk_comb = "
              "rnx2rtkp forward / combined wall time, fwd_fix / cmb_fix their fix rates (Q=1), sg/comb <= 1 is the "
              "target; +4imu / +imu0 = the same files solved with the cluster / IMU 0 alone fused\n",
              c.repeats);
  for (const auto& [name, value] : results) std::printf("RESULT %s %s\n", name.c_str(), value.c_str());
  std::printf("RESULT bench_total_s %.1f\n", std::chrono::duration<double>(Clock::now() - benchStart).count());
  return 0;
}
