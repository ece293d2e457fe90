// What the slip stage costs (issue 10's benchmark), timed end to end as solve_bench does:
//   (a) the same batch solve with `slip_repair: false` (breaks only start new arcs) and `true`
//       (every break's jump estimated, validated and repaired), and rnx2rtkp combined on the same
//       files, the runs interleaved (off, on, rnx2rtkp; then again) so a load change hits all;
//       on ../shared/data/nagoya_static with 40 slips injected (`inject-slips --random 40 --seed 1
//       --both-bands-probability 0.3`) and on ../shared/data/sim_drive_a with the 4-IMU cluster;
//       seconds (median), the on/off ratio, both over rnx2rtkp, and summary.json's slips.seconds;
//   (b) the worst case: every satellite and carrier of nagoya_static slips at one epoch (mid
//       session, `inject-slips --slips @K:SAT:SIGNAL:CYCLES,...`, 1..10 cycles of either sign),
//       its time beside the clean file's, and what the stage decided (summary.json "slips" block,
//       slips.csv scored against the injected truth).
// Usage: slip_bench [--repeats N (3)] [--timeout S (600)] [--work DIR]
// Environment: SLIPGUARD_SHARED_DATA, SLIPGUARD_BIN as for solve_bench.
#include "solve_bench_inputs.h"

#include "slipguard/core/warnings.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/slip_injection.h"
#include "slipguard/io/solution_scoring.h"
#include "slipguard/io/truth_file.h"

#include <cstdio>
#include <cstdlib>
#include <set>

namespace {

using namespace slipguard::bench;

struct Context {
  std::string slipguard;
  bool haveRtklib = false;
  int repeats = 3;
  double timeout = 600;
  fs::path work;
};

std::vector<std::pair<std::string, std::string>> results;  // RESULT lines, in order
void result(const std::string& name, double v, const char* f = "%.4g") { results.emplace_back(name, fmt(v, f)); }

/// A solve config as solve_bench writes it, plus the slip_repair switch.
fs::path writeConfig(const Dataset& d, const fs::path& dir, const std::string& tag, bool slipRepair) {
  const fs::path yaml = dir / ("solve_" + tag + ".yaml"), out = dir / ("out_" + tag);
  writeSolveConfig(d, d.variants.front(), yaml, out);
  std::ofstream(yaml, std::ios::app) << "slip_repair: " << (slipRepair ? "true" : "false") << "\n";
  fs::remove_all(out);  // no stale summary.json
  return yaml;
}

/// The "slips" object of a summary.json as one line of key value pairs.
std::string slipsBlock(const fs::path& summary) {
  const std::string json = readText(summary);
  const auto at = json.find("\"slips\"");
  if (at == std::string::npos) return "(no slips block)";
  std::string block = json.substr(at, json.find('}', at) - at + 1);
  block.erase(std::remove_if(block.begin(), block.end(), [](char ch) { return ch == '\n' || ch == '"'; }), block.end());
  return block;
}

double slipSeconds(const fs::path& out) {
  const std::string json = readText(out / "summary.json");
  const auto at = json.find("\"slips\"");
  if (at == std::string::npos) return -1;
  return jsonNumber(json.substr(at), "seconds").value_or(-1);
}

/// slips.csv of `out` scored against `truth`, counting only the carriers the solve used
/// (ambiguities.csv; as the tests' slipScoreOf: a satellite below the mask cannot be detected).
void printScore(const fs::path& out, const fs::path& truth, const std::string& key) {
  if (!fs::exists(out / "slips.csv") || !fs::exists(truth)) return;
  std::set<std::pair<std::string, std::string>> used;
  std::istringstream arcs(readText(out / "ambiguities.csv"));
  std::string line;
  std::getline(arcs, line);  // header: arc,sat,signal,...
  while (std::getline(arcs, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1), e = line.find(',', b + 1);
    used.insert({line.substr(a + 1, b - a - 1), line.substr(b + 1, e - b - 1)});
  }
  std::vector<slipguard::io::SlipTruth> kept;
  for (const auto& t : slipguard::io::readSlipsTruthCsv(truth.string()))
    if (used.count({t.sat, t.signal})) kept.push_back(t);
  const auto s = slipguard::io::scoreSlips(slipguard::io::readSlipsCsv((out / "slips.csv").string()), kept);
  std::printf("    slips vs truth: %zu injected, %zu detected, %zu repaired exactly, %zu false alarms\n", s.injected,
              s.detected, s.repairedExact, s.falseAlarms);
  result(key + ".injected", static_cast<double>(s.injected), "%.0f");
  result(key + ".detected", static_cast<double>(s.detected), "%.0f");
  result(key + ".repaired_exact", static_cast<double>(s.repairedExact), "%.0f");
  result(key + ".false_alarms", static_cast<double>(s.falseAlarms), "%.0f");
}

/// (a): slip_repair off / on / rnx2rtkp combined, interleaved.
void benchOverhead(const Context& c, const Dataset& d, const fs::path& truth) {
  const fs::path dir = c.work / d.name;
  fs::create_directories(dir);
  const fs::path off = writeConfig(d, dir, "off", false), on = writeConfig(d, dir, "on", true);
  std::vector<std::function<RunResult(int)>> jobs;
  for (const auto& [yaml, tag] : {std::pair{off, "off"}, std::pair{on, "on"}}) {
    const std::string log = (dir / (std::string("solve_") + tag + ".log")).string();
    jobs.push_back([&c, yaml = yaml, log](int) { return runChild({c.slipguard, "solve", yaml.string()}, log, c.timeout); });
  }
  const fs::path pos = dir / "rtklib_combined.pos";
  if (c.haveRtklib) {
    const fs::path conf = dir / "rtklib_combined.conf";
    writeRtklibConfig(conf, rtklibOverrides(d, "combined"));
    std::vector<std::string> args{"rnx2rtkp", "-k", conf.string(), "-o", pos.string(), d.rover.string(), d.base.string()};
    for (const auto& n : d.nav) args.push_back(n.string());
    const std::string log = (dir / "rtklib_combined.log").string();
    jobs.push_back([args, log, &c](int) { return runChild(args, log, c.timeout); });
  }
  std::printf("  %s: solve with slip_repair false / true%s, interleaved x%d ...\n", d.name.c_str(),
              c.haveRtklib ? " + rnx2rtkp combined" : "", c.repeats);
  std::fflush(stdout);
  const std::vector<Timed> t = timeInterleaved(c.repeats, jobs);
  const std::string key = d.name;
  const char* names[3] = {"slip_repair false", "slip_repair true", "rnx2rtkp combined"};
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!t[i].ok) {
      std::printf("    %-18s %s\n", names[i], t[i].error.c_str());
      continue;
    }
    std::printf("    %-18s %6.2f s (min %.2f, max %.2f; CPU %.2f s)", names[i], t[i].seconds, t[i].minSeconds,
                t[i].maxSeconds, t[i].cpuSeconds);
    if (i < 2) {
      const fs::path out = dir / (i == 0 ? "out_off" : "out_on");
      const std::string summary = readText(out / "summary.json");
      std::printf(", fixed %.1f %%, slips stage %.2f s", 100 * jsonNumber(summary, "fix_rate").value_or(0), slipSeconds(out));
      result(key + (i == 0 ? ".repair_off_s" : ".repair_on_s"), t[i].seconds);
      result(key + (i == 0 ? ".repair_off_fix_rate" : ".repair_on_fix_rate"), jsonNumber(summary, "fix_rate").value_or(0));
      if (i == 1) result(key + ".slip_stage_s", slipSeconds(out));
    } else {
      std::printf(", fixed %.1f %%", 100 * posFixRate(pos));
      result(key + ".rtklib_combined_s", t[i].seconds);
      result(key + ".rtklib_combined_fix_rate", posFixRate(pos));
    }
    std::printf("\n");
  }
  if (t[0].ok && t[1].ok) {
    std::printf("    ratio on / off %.2f (CPU %.2f): the slip logic adds %.2f s\n", t[1].seconds / t[0].seconds,
                t[1].cpuSeconds / t[0].cpuSeconds, t[1].seconds - t[0].seconds);
    result(key + ".ratio_on_over_off", t[1].seconds / t[0].seconds);
    result(key + ".cpu_ratio_on_over_off", t[1].cpuSeconds / t[0].cpuSeconds);
  }
  if (t.size() == 3 && t[2].ok && t[1].ok) {
    std::printf("    ratio to rnx2rtkp combined: off %.2f, on %.2f\n", t[0].seconds / t[2].seconds, t[1].seconds / t[2].seconds);
    result(key + ".ratio_off_over_rtklib_combined", t[0].seconds / t[2].seconds);
    result(key + ".ratio_on_over_rtklib_combined", t[1].seconds / t[2].seconds);
  }
  std::printf("    stage (slip_repair true): %s\n", slipsBlock(dir / "out_on" / "summary.json").c_str());
  printScore(dir / "out_on", truth, key);
}

/// --slips list naming every carrier of every satellite at the middle epoch of `rover`.
std::string everySatelliteAtOnce(const fs::path& rover, std::size_t& epochIndex, std::size_t& carriers) {
  slipguard::WarningLog warnings;
  warnings.setSink(nullptr);
  slipguard::gnss::RinexObsReader reader(rover.string(), &warnings);
  std::vector<slipguard::gnss::ObservationEpoch> epochs;
  for (slipguard::gnss::ObservationEpoch e; reader.next(e);) epochs.push_back(e);
  epochIndex = epochs.size() / 2;
  std::string list;
  carriers = 0;
  for (const auto& sat : epochs.at(epochIndex).satellites)
    for (const auto& [code, v] : sat.values) {
      if (!slipguard::gnss::isCarrierPhaseCode(code) || !v.valid()) continue;
      // 1..10 cycles, either sign, spread over the carriers (not one common jump, which a DD
      // would not see at all).
      const long cycles = (1 + static_cast<long>(carriers * 7 % 10)) * (carriers % 2 ? -1 : 1);
      list += (list.empty() ? "@" : ",@") + std::to_string(epochIndex) + ":" + sat.sat.toString() + ":" + code + ":" +
              std::to_string(cycles);
      ++carriers;
    }
  return list;
}

/// (b): every satellite at one epoch, beside the clean file.
void benchWorstCase(const Context& c, Dataset d) {
  const fs::path dir = c.work / "all_at_once";
  fs::create_directories(dir);
  std::size_t epoch = 0, carriers = 0;
  const std::string list = everySatelliteAtOnce(d.rover, epoch, carriers);
  const fs::path slipped = dir / "rover_all_slipped.obs", truth = dir / "slips_truth.csv";
  const RunResult inj = runChild({c.slipguard, "inject-slips", d.rover.string(), slipped.string(), "--slips", list,
                                  "--truth-out", truth.string()},
                                 (dir / "inject.log").string(), c.timeout);
  if (!inj.ok) {
    std::printf("  SKIP worst case: inject-slips failed:\n%s\n", tail(inj.log).c_str());
    return;
  }
  Dataset clean = d;
  clean.name = "clean";
  d.rover = slipped;
  const fs::path cleanYaml = writeConfig(clean, dir, "clean", true), slippedYaml = writeConfig(d, dir, "slipped", true);
  std::printf("  worst case: %zu carriers of every satellite slip at epoch %zu of %s; solve clean / slipped, "
              "interleaved x%d ...\n", carriers, epoch, d.name.c_str(), c.repeats);
  std::fflush(stdout);
  const std::vector<Timed> t = timeInterleaved(
      c.repeats, {[&](int) { return runChild({c.slipguard, "solve", cleanYaml.string()}, (dir / "clean.log").string(), c.timeout); },
                  [&](int) { return runChild({c.slipguard, "solve", slippedYaml.string()}, (dir / "slipped.log").string(), c.timeout); }});
  for (int i = 0; i < 2; ++i) {
    const fs::path out = dir / (i ? "out_slipped" : "out_clean");
    if (!t[i].ok) {
      std::printf("    %-8s %s\n", i ? "slipped" : "clean", t[i].error.c_str());
      continue;
    }
    const std::string summary = readText(out / "summary.json");
    std::printf("    %-8s %6.2f s (CPU %.2f s), fixed %.1f %%, slips stage %.2f s\n", i ? "slipped" : "clean", t[i].seconds,
                t[i].cpuSeconds, 100 * jsonNumber(summary, "fix_rate").value_or(0), slipSeconds(out));
    result(std::string("all_at_once.") + (i ? "slipped_s" : "clean_s"), t[i].seconds);
    result(std::string("all_at_once.") + (i ? "slipped_fix_rate" : "clean_fix_rate"), jsonNumber(summary, "fix_rate").value_or(0));
  }
  if (t[0].ok && t[1].ok) {
    std::printf("    ratio slipped / clean %.2f\n", t[1].seconds / t[0].seconds);
    result("all_at_once.ratio_slipped_over_clean", t[1].seconds / t[0].seconds);
    result("all_at_once.carriers", static_cast<double>(carriers), "%.0f");
  }
  std::printf("    stage: %s\n", slipsBlock(dir / "out_slipped" / "summary.json").c_str());
  printScore(dir / "out_slipped", truth, "all_at_once");
}

}  // namespace

int main(int argc, char** argv) {
  Context c;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool hasValue = i + 1 < argc;
    if (a == "--repeats" && hasValue) c.repeats = std::max(1, std::atoi(argv[++i]));
    else if (a == "--timeout" && hasValue) c.timeout = std::atof(argv[++i]);
    else if (a == "--work" && hasValue) c.work = argv[++i];
    else {
      std::fprintf(stderr, "usage: slip_bench [--repeats N (3)] [--timeout S (600)] [--work DIR]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  const auto environment = benchEnvironment("slip_bench", SLIPGUARD_BINARY, SLIPGUARD_SHARED_DATA_DIR, c.work);
  if (!environment) return 2;
  const std::string data = environment->data;
  c.slipguard = environment->slipguard;
  c.work = environment->work;
  c.haveRtklib = environment->haveRtklib;
  const auto start = Clock::now();
  std::printf("  %d runs per measurement\n", c.repeats);

  // nagoya_static as solve_bench solves it, its rover file with 40 injected slips.
  const Dataset nagoya = nagoyaDataset(data);
  const fs::path n = fs::path(data) / nagoya.name;
  Dataset drive = simDriveDataset(data);
  const fs::path s = fs::path(data) / drive.name;
  drive.variants = {Variant{"+4imu", s / "imu.csv", s / "cluster.yaml", {}}};

  if (!fs::exists(nagoya.rover) || !fs::exists(nagoya.base)) {
    std::printf("  SKIP nagoya_static (and the worst case): %s not found\n", n.string().c_str());
  } else {
    const fs::path dir = c.work / "nagoya_static_40";
    fs::create_directories(dir);
    Dataset slipped = nagoya;
    slipped.name = "nagoya_static_40slips";
    slipped.rover = dir / "rover_40slips.obs";
    const fs::path truth = dir / "slips_truth.csv";
    const RunResult inj = runChild({c.slipguard, "inject-slips", nagoya.rover.string(), slipped.rover.string(), "--random",
                                    "40", "--seed", "1", "--both-bands-probability", "0.3", "--truth-out", truth.string()},
                                   (dir / "inject.log").string(), c.timeout);
    if (inj.ok) benchOverhead(c, slipped, truth);
    else std::printf("  SKIP nagoya_static_40slips: inject-slips failed:\n%s\n", tail(inj.log).c_str());
  }
  if (!fs::exists(drive.rover) || !fs::exists(s / "imu.csv")) std::printf("  SKIP sim_drive_a: %s not found\n", s.string().c_str());
  else benchOverhead(c, drive, s / "slips_truth.csv");
  if (fs::exists(nagoya.rover)) benchWorstCase(c, nagoya);

  for (const auto& [name, value] : results) std::printf("RESULT %s %s\n", name.c_str(), value.c_str());
  std::printf("RESULT bench_total_s %.1f\n", std::chrono::duration<double>(Clock::now() - start).count());
  return 0;
}
