// Long baselines (issue 24), the README's table: data/sim_long_{10,20,40}km.yaml (15 min, 1 Hz,
// G+E+C L1+L2) simulated, solved GNSS-only with the defaults (ionosphere / troposphere auto) and
// with today's short-baseline model (ionosphere: off, troposphere: model), and run through
// rnx2rtkp combined with the broadcast ionosphere and with est-stec on the same files: fix rate
// over all epochs and over those after the first 5 minutes, horizontal and vertical RMS of the
// fixed epochs (of all where none is fixed), fixed DDs against the simulator's integers, wall
// time (the solve in this process, rnx2rtkp as a child). Then variants: the 4-IMU cluster at
// 40 km, L1 only at 10 km, three times the ionosphere with 3 cm wet delays, the first 60 / 120 s
// alone, and the real 5.3 km sessions (sept_3034, cssrlib_078 in ../shared/data, where present)
// with the ionosphere off, float and weighted.
// Run: long_baseline_bench [OUT_DIR] (default /tmp/slipguard_long_baseline_bench).
#include "bench_process.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"
#include "slipguard/core/warnings.h"
#include "slipguard/graph/solve_run.h"
#include "slipguard/io/ambiguity_scoring.h"
#include "slipguard/io/pos_file.h"
#include "slipguard/io/solution_scoring.h"
#include "slipguard/io/solve_config.h"
#include "slipguard/io/truth_file.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <cstdio>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

namespace {

using namespace slipguard;
namespace fs = std::filesystem;

struct Row {
  std::string name;
  io::AccuracyScore all, late, fixed;
  double seconds = 0.0;
  std::string integers;  // fixed / right / wrong, or empty (RTKLIB)
};

// Fix rate and accuracy of a .pos against truth.csv: all epochs, and those at or after start + 300 s.
void score(const std::vector<io::PosRecord>& pos, const std::vector<io::TruthRecord>& truth, Row& row) {
  std::vector<io::SolutionPoint> all, late, fixed;
  for (const auto& r : pos) {
    all.push_back({r.time, r.ecef, r.quality});
    if (r.time - pos.front().time >= 300.0 - 1e-6) late.push_back(all.back());
    if (r.quality == 1) fixed.push_back(all.back());
  }
  auto truthAt = [&](const GpsTime& t) -> std::optional<Eigen::Vector3d> {
    Eigen::Vector3d p;
    if (!io::interpolateTruth(truth, t, p)) return std::nullopt;
    return p;
  };
  row.all = io::scoreAccuracy(all, truthAt);
  row.late = io::scoreAccuracy(late, truthAt);
  row.fixed = io::scoreAccuracy(fixed, truthAt);
}

void print(const std::string& baseline, const Row& r) {
  const bool anyFixed = r.all.fixRate > 0.0;
  const io::AccuracyScore& s = anyFixed ? r.fixed : r.all;
  std::printf("| %s | %s | %.1f %% | %.1f %% | %.2f / %.2f cm%s | %.1f %% | %s | %.2f s |\n", baseline.c_str(), r.name.c_str(),
              100.0 * r.all.fixRate, 100.0 * r.late.fixRate, 100.0 * s.horizontalRms, 100.0 * s.verticalRms,
              anyFixed ? "" : " (float)", 100.0 * r.all.wrongFixRate, r.integers.c_str(), r.seconds);
}

// Solves `yaml` (written into out/solve.yaml, output in out/out) in this process, timed.
io::SolveConfig solveTimed(const std::string& out, const std::string& yaml, Row& row) {
  fs::create_directories(out);
  std::ofstream(out + "/solve.yaml") << yaml << "output_dir: " << out << "/out\n";
  const io::SolveConfig config = io::readSolveConfig(out + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  const auto start = bench::Clock::now();
  graph::runSolve(config, warnings);
  row.seconds = std::chrono::duration<double>(bench::Clock::now() - start).count();
  return config;
}

Row solve(const std::string& sim, const std::string& out, const std::string& extra, const std::string& name,
          const std::vector<io::TruthRecord>& truth) {
  Row row;
  row.name = name;
  const io::SolveConfig config = solveTimed(out,
                                            "rover: " + sim + "/rover.obs\nbase: " + sim + "/base.obs\nnav: [" + sim +
                                                "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n" + extra,
                                            row);
  score(io::readPosFile(config.outputDir + "/solution.pos"), truth, row);
  const io::AmbiguityTruthTable integers(io::readAmbiguitiesTruthCsv(sim + "/ambiguities_truth.csv"));
  const auto rows = io::readAmbiguitiesCsv(config.outputDir + "/ambiguities.csv");
  const io::AmbiguityScore dd = io::scoreFixedDds(
      rows, io::simulatedDdTruth(integers, io::commonShifts(io::readSlipsCsv(config.outputDir + "/slips.csv"), integers, rows)));
  row.integers = std::to_string(dd.fixedDd) + " / " + std::to_string(dd.right) + " / " + std::to_string(dd.wrong);
  return row;
}

Row rtklib(const std::string& sim, const std::string& out, const std::string& ionoopt, const Eigen::Vector3d& base,
           const std::vector<io::TruthRecord>& truth) {
  const std::string conf = out + "/rtklib_" + ionoopt + ".conf", pos = out + "/rtklib_" + ionoopt + ".pos";
  char text[512];
  std::snprintf(text, sizeof text,
                "pos1-posmode =kinematic\npos1-frequency =2\npos1-soltype =combined\npos1-elmask =15\npos1-ionoopt =%s\n"
                "pos1-tropopt =saas\npos1-sateph =brdc\npos1-navsys =41\npos2-armode =continuous\npos2-arthres =3\n"
                "out-solformat =xyz\nant2-postype =xyz\nant2-pos1 =%.4f\nant2-pos2 =%.4f\nant2-pos3 =%.4f\n",
                ionoopt.c_str(), base.x(), base.y(), base.z());
  std::ofstream(conf) << text;
  const bench::RunResult run = bench::runChild({"rnx2rtkp", "-k", conf, "-o", pos, sim + "/rover.obs", sim + "/base.obs",
                                                sim + "/brdc.nav"},
                                               out + "/rtklib_" + ionoopt + ".log", 600.0);
  Row row;
  row.name = "RTKLIB combined, " + ionoopt;
  row.seconds = run.wallSeconds;
  if (run.ok) score(io::readPosFile(pos), truth, row);
  return row;
}

// data/sim_long_<km>km.yaml with `edits` (text -> replacement) applied, simulated into dir.
std::string simulateVariant(const std::string& dir, int km, const std::vector<std::pair<std::string, std::string>>& edits) {
  const std::string path = std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_long_" + std::to_string(km) + "km.yaml";
  std::string text = bench::readText(path);
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("long_baseline_bench: '" + from + "' not in " + path);
    text.replace(at, from.size(), to);
  }
  sim::runSimulation(sim::parseScenario(text, path), dir);
  return dir;
}

// A real session: fix rate, and the errors against `point` where given.
void realSession(const std::string& name, const std::string& out, const std::string& yaml,
                 const std::optional<Eigen::Vector3d>& point) {
  Row row;
  row.name = name;
  const io::SolveConfig config = solveTimed(out, yaml, row);
  const auto pos = io::readPosFile(config.outputDir + "/solution.pos");
  std::vector<io::SolutionPoint> all, fixed;
  for (const auto& r : pos) {
    all.push_back({r.time, r.ecef, r.quality});
    if (r.quality == 1) fixed.push_back(all.back());
  }
  auto at = [&](const GpsTime&) { return point; };
  row.all = io::scoreAccuracy(all, at);
  row.late = row.all;
  row.fixed = io::scoreAccuracy(fixed, at);
  if (!point) {
    std::size_t n = 0;
    for (const auto& r : pos) n += r.quality == 1;
    std::printf("| %s | %.1f %% of %zu epochs fixed (no truth) | %.2f s |\n", name.c_str(),
                pos.empty() ? 0.0 : 100.0 * static_cast<double>(n) / static_cast<double>(pos.size()), pos.size(), row.seconds);
    return;
  }
  const io::AccuracyScore& s = row.all.fixRate > 0 ? row.fixed : row.all;
  std::printf("| %s | %.1f %% of %zu epochs fixed, h / v RMS %.2f / %.2f cm%s | %.2f s |\n", name.c_str(),
              100.0 * row.all.fixRate, row.all.epochs, 100.0 * s.horizontalRms, 100.0 * s.verticalRms,
              row.all.fixRate > 0 ? "" : " (float)", row.seconds);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = argc > 1 ? argv[1] : "/tmp/slipguard_long_baseline_bench";
  const Eigen::Vector3d base = geodeticToEcef({35.1548 * constants::kPi / 180.0, 136.9661 * constants::kPi / 180.0, 60.0});
  std::printf("| baseline | run | fixed | fixed after 5 min | h / v RMS (fixed) | fixed > 10 cm off | fixed DDs / right / wrong | wall |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const int km : {10, 20, 40}) {
    const std::string name = std::to_string(km) + " km";
    const std::string dir = root + "/" + std::to_string(km) + "km", sim = dir + "/sim";
    sim::runSimulation(sim::loadScenario(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_long_" + std::to_string(km) + "km.yaml"), sim);
    const auto truth = io::readTruthCsv(sim + "/truth.csv");
    print(name, solve(sim, dir + "/auto", "", "slipguard, auto (ionosphere + wet delay estimated)", truth));
    print(name, solve(sim, dir + "/iono_only", "troposphere: model\n", "slipguard, ionosphere only", truth));
    print(name, solve(sim, dir + "/off", "ionosphere: off\ntroposphere: model\n", "slipguard, off / model (before)", truth));
    for (const char* ionoopt : {"brdc", "est-stec"}) print(name, rtklib(sim, dir, ionoopt, base, truth));
  }

  std::printf("\nVariants (15 min unless said; auto unless said)\n\n");
  std::printf("| baseline | run | fixed | fixed after 5 min | h / v RMS (fixed) | fixed > 10 cm off | fixed DDs / right / wrong | wall |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  {
    const std::string sim = root + "/40km/sim";
    const auto truth = io::readTruthCsv(sim + "/truth.csv");
    print("40 km", solve(sim, root + "/40km/cluster", "imu: " + sim + "/imu.csv\ncluster: " + sim + "/cluster.yaml\n",
                         "slipguard, 4-IMU cluster", truth));
  }
  {
    const std::string sim = root + "/10km/sim";
    const auto truth = io::readTruthCsv(sim + "/truth.csv");
    print("10 km", solve(sim, root + "/10km/l1_auto", "frequencies: 1\n", "slipguard, L1 only", truth));
    print("10 km", solve(sim, root + "/10km/l1_off", "frequencies: 1\nionosphere: off\ntroposphere: model\n",
                         "slipguard, L1 only, off / model (before)", truth));
  }
  for (const int km : {20, 40}) {
    const std::string dir = root + "/" + std::to_string(km) + "km_hard";
    const std::string sim = simulateVariant(dir + "/sim", km, {{"iono_residual_per_km: 3.0e-4", "iono_residual_per_km: 9.0e-4"},
                                                              {"tropo_wet_sigma_m: ", "tropo_wet_sigma_m: 0.03  # was "}});
    print(std::to_string(km) + " km", solve(sim, dir + "/auto", "", "slipguard, 3x the ionosphere, 3 cm wet delays",
                                            io::readTruthCsv(sim + "/truth.csv")));
  }
  for (const int seconds : {60, 120}) {
    const std::string dir = root + "/40km_" + std::to_string(seconds) + "s";
    const std::string sim = simulateVariant(dir + "/sim", 40, {{"duration_s: 900", "duration_s: " + std::to_string(seconds)}});
    const auto truth = io::readTruthCsv(sim + "/truth.csv");
    const std::string label = "the first " + std::to_string(seconds) + " s, ";
    print("40 km", solve(sim, dir + "/weighted", "", "slipguard, " + label + "weighted", truth));
    print("40 km", solve(sim, dir + "/float", "ionosphere: float\n", "slipguard, " + label + "float", truth));
  }

  const std::string data = SLIPGUARD_SHARED_DATA_DIR;
  std::printf("\nReal 5.3 km sessions (L1+L2)\n\n| session | result | wall |\n|---|---|---|\n");
  const std::string base3034 = "base_position_ecef: [-3959400.631, 3385704.533, 3667523.111]\n";
  for (const char* iono : {"off", "float", "weighted"}) {
    const std::string mode = std::string("ionosphere: ") + iono + "\n";
    if (fs::exists(data + "/sept_3034/SEPT265G.21O"))
      realSession(std::string("sept_3034, ") + mode.substr(0, mode.size() - 1), root + "/sept_" + iono,
                  "rover: " + data + "/sept_3034/SEPT265G.21O\nbase: " + data + "/sept_3034/3034265G.21O\nnav: [" + data +
                      "/sept_3034/SEPT2650.21P]\n" + base3034 + "systems: [G, E, J]\nfrequencies: 2\n" + mode,
                  std::nullopt);
    if (fs::exists(data + "/cssrlib_078/SEPT078M.21O"))
      realSession(std::string("cssrlib_078 (60 s), ") + mode.substr(0, mode.size() - 1), root + "/cssrlib_" + iono,
                  "rover: " + data + "/cssrlib_078/SEPT078M.21O\nbase: " + data + "/cssrlib_078/3034078M1.21O\nnav: [" +
                      data + "/cssrlib_078/SEPT078M.21P]\n" + base3034 + "systems: [G, E, C, J]\nfrequencies: 2\n" + mode,
                  Eigen::Vector3d(-3962108.673, 3381309.574, 3668678.638));
  }
  return 0;
}
