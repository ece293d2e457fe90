#pragma once
// Runs the batch smoother on a shared data set from a config written into a scratch folder and
// scores its solution.pos.
#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"
#include "slipguard/core/warnings.h"
#include "slipguard/gnss/carrier_outages.h"
#include "slipguard/graph/solve_run.h"
#include "slipguard/io/pos_file.h"
#include "slipguard/io/solution_scoring.h"
#include "slipguard/io/solve_config.h"
#include "slipguard/io/truth_file.h"
#include "test_support.h"

#include <iostream>
#include <map>
#include <optional>
#include <string>

namespace slipguard::test {

/// Writes `yaml` as solve.yaml into a fresh scratch folder (sub-folder `name`), solves it,
/// returns the parsed config (output under the same folder).
/// A fresh sub-folder `name` of the running test's scratch folder, leaving its siblings alone.
inline std::string testSubfolder(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "slipguard_tests" /
                                    (std::string(info->test_suite_name()) + "." + info->name()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline io::SolveConfig solveYaml(const std::string& yaml, const std::string& name, graph::SolveRunReport* report = nullptr) {
  const std::string dir = testSubfolder(name);
  writeFile(dir + "/solve.yaml", yaml);
  const io::SolveConfig config = io::readSolveConfig(dir + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  const graph::SolveRunReport r = graph::runSolve(config, warnings);
  if (report) *report = r;
  return config;
}

inline std::vector<io::PosRecord> solutionOf(const io::SolveConfig& config) {
  return io::readPosFile(config.outputDir + "/solution.pos");
}

inline std::string summaryOf(const io::SolveConfig& config) { return readFile(config.outputDir + "/summary.json"); }

/// The first number after "key": in summary.json (-1 when absent).
inline double summaryNumber(const std::string& summary, const std::string& key) {
  const auto at = summary.find("\"" + key + "\"");
  return at == std::string::npos ? -1.0 : std::stod(summary.substr(summary.find(':', at) + 1));
}

/// A session read and its batch options, for tests that run the smoother's parts themselves.
struct BatchSetup {
  io::SolveConfig config;
  graph::Session session;
  graph::SmootherOptions options;
};

/// sim_drive_a (../shared/data) GNSS-only, G+E+C, read into a scratch folder `name`.
inline BatchSetup simDriveABatch(const std::string& dir, const std::string& name) {
  const std::string scratch = testSubfolder(name);
  writeFile(scratch + "/solve.yaml", "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                         "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n");
  BatchSetup b;
  b.config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  b.session = graph::readSession(b.config, warnings);
  b.options = graph::smootherOptions(b.config, b.session.interval);
  return b;
}

/// nagoya_static (../shared/data): rover and base with the surveyed base, the given systems
/// ("[G, E, C, J]") and number of bands.
inline std::string nagoyaYaml(const std::string& dir, const std::string& systems, int frequencies) {
  return "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
         "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\nsystems: " + systems +
         "\nfrequencies: " + std::to_string(frequencies) + "\n";
}

/// nagoya_static's surveyed rover antenna (its rover_position.txt).
inline Eigen::Vector3d nagoyaRoverTruth() {
  return geodeticToEcef({35.13469901 * constants::kDegToRad, 136.97757549 * constants::kDegToRad, 104.8626});
}

/// One line: epochs, fix rate, horizontal and vertical RMS, p95 and wrong fixes of `s`.
inline void printScore(const std::string& name, const io::AccuracyScore& s) {
  std::cout << name << ": " << s.epochs << " epochs, fix " << 100.0 * s.fixRate << " %, h rms " << s.horizontalRms * 1e3
            << " mm, v rms " << s.verticalRms * 1e3 << " mm, h p95 " << s.horizontalP95 * 1e3 << " mm, wrong fixes "
            << 100.0 * s.wrongFixRate << " %\n";
}

/// Fix rate and ENU errors against a fixed point.
inline io::AccuracyScore scoreAgainstPoint(const std::vector<io::PosRecord>& solution, const Eigen::Vector3d& truth) {
  std::vector<io::SolutionPoint> points;
  for (const auto& r : solution) points.push_back({r.time, r.ecef, r.quality});
  return io::scoreAccuracy(points, [&](const GpsTime&) { return std::optional<Eigen::Vector3d>(truth); });
}

/// Fix rate and errors against a truth.csv trajectory (epochs outside it are not scored).
inline io::AccuracyScore scoreAgainstTruth(const std::vector<io::PosRecord>& solution,
                                           const std::vector<io::TruthRecord>& truth) {
  std::vector<io::SolutionPoint> points;
  for (const auto& r : solution) points.push_back({r.time, r.ecef, r.quality});
  return io::scoreAccuracy(points, [&](const GpsTime& t) -> std::optional<Eigen::Vector3d> {
    Eigen::Vector3d p;
    if (!io::interpolateTruth(truth, t, p)) return std::nullopt;
    return p;
  });
}

/// The solve's slips.csv scored against a slips_truth.csv, counting only the truth slips on
/// carriers the solve observed at that time (io::slipsOnObservedCarriers); re-acquisitions
/// sorted by the outages of `rover` where given.
inline io::SlipScore slipScoreOf(const io::SolveConfig& config, const std::string& truthCsv, const std::string& rover = "") {
  std::optional<gnss::CarrierOutages> outages;
  if (!rover.empty()) outages.emplace(rover);
  io::OutageLookup outageOf;
  if (outages) outageOf = [&outages](const io::SlipTruth& s) { return outages->before(s.sat, s.signal, s.time); };
  const auto truth = io::slipsOnObservedCarriers(io::readSlipsTruthCsv(truthCsv), config.outputDir + "/ambiguities.csv");
  return io::scoreSlips(io::readSlipsCsv(config.outputDir + "/slips.csv"), truth, 0.5, outageOf);
}

/// "detected d of n, repaired exactly r, false alarms f (by status)" for a test's log.
inline std::string describe(const io::SlipScore& s) {
  return "detected " + std::to_string(s.detected) + " of " + std::to_string(s.injected) + ", repaired exactly " +
         std::to_string(s.repairedExact) + ", false alarms " + std::to_string(s.falseAlarms) + " (" +
         std::to_string(s.falseRejected) + " rejected, " + std::to_string(s.falseNewArcs) + " new arcs, " +
         std::to_string(s.falseRepairs) + " repaired)";
}

}  // namespace slipguard::test
