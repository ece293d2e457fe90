// Long baselines (issue 24), the README's table: data/sim_long_{10,20,40}km.yaml (15 min, 1 Hz,
// G+E+C L1+L2) simulated, solved GNSS-only with the defaults (ionosphere / troposphere auto) and
// with today's short-baseline model (ionosphere: off, troposphere: model), and run through
// rnx2rtkp combined with the broadcast ionosphere and with est-stec on the same files: fix rate
// over all epochs and over those after the first 5 minutes, horizontal and vertical RMS of the
// fixed epochs (of all where none is fixed), fixed DDs against the simulator's integers, wall
// time (the solve in this process, rnx2rtkp as a child).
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

Row solve(const std::string& sim, const std::string& out, const std::string& extra, const std::string& name,
          const std::vector<io::TruthRecord>& truth) {
  fs::create_directories(out);
  const std::string yaml = out + "/solve.yaml";
  std::ofstream(yaml) << "rover: " << sim << "/rover.obs\nbase: " << sim << "/base.obs\nnav: [" << sim
                      << "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\noutput_dir: " << out << "/out\n"
                      << extra;
  const io::SolveConfig config = io::readSolveConfig(yaml);
  WarningLog warnings;
  warnings.setSink(nullptr);
  Row row;
  row.name = name;
  const auto start = bench::Clock::now();
  graph::runSolve(config, warnings);
  row.seconds = std::chrono::duration<double>(bench::Clock::now() - start).count();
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
  return 0;
}
