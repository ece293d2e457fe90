// Bad IMU input to `solve` (issue 9), on a short drive of the project's own simulator: a log
// that does not cover the GNSS span (solved over the covered span, the rest counted), a cluster
// description whose ids do not match the log, imu_select naming an IMU that does not exist, time
// going backwards in the log (rows skipped and counted), an empty log, a gap inside the log, only
// one of imu/cluster given. Errors name the file and come before anything is written.
#include "solve_test_support.h"

#include "slipguard/core/error.h"
#include "slipguard/imu/imu_log.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include <unistd.h>

namespace slipguard::test {
namespace {

// 70 s of the demo drive (30 s static, then moving), simulated once for the whole suite.
class SolveImuBadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest -j runs each test of the suite in its own process, and a
    // shared folder was removed by one while another simulated into it.
    dir_ = (std::filesystem::temp_directory_path() / "slipguard_tests" /
            ("SolveImuBadInput." + std::to_string(::getpid())))
               .string();
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::ifstream in(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive.yaml");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string shortened = std::regex_replace(text, std::regex("duration_s: 300"), "duration_s: 70");
    sim::runSimulation(sim::parseScenario(shortened, std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive.yaml"), dir_);
    std::ifstream log(dir_ + "/imu.csv");
    for (std::string line; std::getline(log, line);) lines_.push_back(line);
  }

  static void TearDownTestSuite() { std::filesystem::remove_all(dir_); }

  static std::string yaml(const std::string& imu, const std::string& cluster, const std::string& extra = "") {
    return "rover: " + dir_ + "/rover.obs\nbase: " + dir_ + "/base.obs\nnav: [" + dir_ +
           "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\nimu: " + imu + "\ncluster: " + cluster + "\n" + extra;
  }
  // The log's rows (after its comment and header lines) whose time satisfies `keep`.
  static std::string filteredLog(const std::string& name, const std::function<bool(double, std::size_t)>& keep) {
    const std::string path = dir_ + "/" + name;
    std::ofstream out(path);
    std::size_t row = 0;
    for (const auto& l : lines_) {
      if (l.empty() || l[0] == '#' || l[0] == 'g') {
        out << l << '\n';
        continue;
      }
      if (keep(std::stod(l.substr(0, l.find(','))), row++)) out << l << '\n';
    }
    return path;
  }
  static double firstTime() {
    for (const auto& l : lines_)
      if (!l.empty() && l[0] != '#' && l[0] != 'g') return std::stod(l.substr(0, l.find(',')));
    return 0;
  }
  // Solves; returns the error message ("" if none) and fills `warnings`.
  static std::string solve(const std::string& yamlText, const std::string& name, WarningLog& warnings,
                           graph::SolveRunReport* report = nullptr) {
    const std::string folder = testSubfolder(name);
    writeFile(folder + "/solve.yaml", yamlText + "output_dir: out\n");
    warnings.setSink(nullptr);
    try {
      const graph::SolveRunReport r = graph::runSolve(io::readSolveConfig(folder + "/solve.yaml"), warnings);
      if (report) *report = r;
    } catch (const Error& e) {
      EXPECT_FALSE(std::filesystem::exists(folder + "/out")) << "output written before the error: " << e.what();
      return e.what();
    }
    return "";
  }

  static std::string dir_;
  static std::vector<std::string> lines_;
};
std::string SolveImuBadInput::dir_;
std::vector<std::string> SolveImuBadInput::lines_;

TEST_F(SolveImuBadInput, ALogThatStopsEarlySolvesTheCoveredSpanAndCountsTheRest) {
  const double t0 = firstTime();
  const std::string log = filteredLog("imu_first_50s.csv", [&](double t, std::size_t) { return t < t0 + 50.0; });
  WarningLog warnings;
  graph::SolveRunReport report;
  EXPECT_EQ(solve(yaml(log, dir_ + "/cluster.yaml"), "early_stop", warnings, &report), "");
  EXPECT_GE(report.epochs, 48u);
  EXPECT_LE(report.epochs, 51u);
  EXPECT_GE(warnings.count(graph::kWarnOutsideImuSpan), 19u);
  EXPECT_GE(report.fixedEpochs, report.epochs - 1);
}

TEST_F(SolveImuBadInput, ALogOutsideTheGnssSpanIsAnError) {
  const double t0 = firstTime();
  // The whole log an hour late: it overlaps no GNSS epoch.
  const std::string log = dir_ + "/imu_an_hour_late.csv";
  std::ofstream out(log);
  for (const auto& l : lines_) {
    if (l.empty() || l[0] == '#' || l[0] == 'g') {
      out << l << '\n';
      continue;
    }
    char time[32];
    std::snprintf(time, sizeof time, "%.6f", std::stod(l.substr(0, l.find(','))) + 3600.0);
    out << time << l.substr(l.find(',')) << '\n';
  }
  out.close();
  EXPECT_GT(t0, 0.0);
  WarningLog warnings;
  const std::string e = solve(yaml(log, dir_ + "/cluster.yaml"), "no_overlap", warnings);
  EXPECT_NE(e.find("overlaps fewer than two GNSS epochs"), std::string::npos) << e;
  EXPECT_NE(e.find("imu_an_hour_late.csv"), std::string::npos) << e;
}

TEST_F(SolveImuBadInput, ClusterIdsThatDoNotMatchTheLog) {
  std::ifstream in(dir_ + "/cluster.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = std::regex_replace(text, std::regex("id: ([0-9])"), "id: 1$1");  // ids 10..13
  writeFile(dir_ + "/cluster_other_ids.yaml", text);
  // The calibration files are named relative to the cluster file: same folder, same names.
  WarningLog warnings;
  const std::string e = solve(yaml(dir_ + "/imu.csv", dir_ + "/cluster_other_ids.yaml"), "ids", warnings);
  EXPECT_FALSE(e.empty());
  EXPECT_NE(e.find("cluster_other_ids.yaml"), std::string::npos) << e;
}

TEST_F(SolveImuBadInput, ImuSelectNamingAnImuThatDoesNotExist) {
  WarningLog warnings;
  const std::string e = solve(yaml(dir_ + "/imu.csv", dir_ + "/cluster.yaml", "imu_select: [0, 7]\n"), "select", warnings);
  EXPECT_NE(e.find("imu_select names IMU 7"), std::string::npos) << e;
}

TEST_F(SolveImuBadInput, TimeGoingBackwardsIsSkippedAndCounted) {
  // Every 500th row is written again 8 rows (two samples of each IMU) later: that IMU's time
  // goes backwards there.
  const std::string path = dir_ + "/imu_backwards.csv";
  std::ofstream out(path);
  std::string held;
  std::size_t row = 0, repeated = 0, heldAt = 0;
  for (const auto& l : lines_) {
    if (l.empty() || l[0] == '#' || l[0] == 'g') {
      out << l << '\n';
      continue;
    }
    out << l << '\n';
    ++row;
    if (!held.empty() && row == heldAt + 8) out << held << '\n', held.clear(), ++repeated;
    if (row % 500 == 0) held = l, heldAt = row;
  }
  out.close();
  WarningLog warnings;
  graph::SolveRunReport report;
  EXPECT_EQ(solve(yaml(path, dir_ + "/cluster.yaml"), "backwards", warnings, &report), "");
  EXPECT_GT(repeated, 10u);
  EXPECT_EQ(warnings.count(imu::kWarnTimeBackwards), repeated);
  EXPECT_GE(report.fixedEpochs, report.epochs - 1);
}

TEST_F(SolveImuBadInput, AnEmptyLogAndAGapInsideTheLogAreErrors) {
  WarningLog warnings;
  const std::string empty = filteredLog("imu_empty.csv", [](double, std::size_t) { return false; });
  std::string e = solve(yaml(empty, dir_ + "/cluster.yaml"), "empty", warnings);
  EXPECT_NE(e.find("imu_empty.csv"), std::string::npos) << e;
  const double t0 = firstTime();
  const std::string gap =
      filteredLog("imu_gap.csv", [&](double t, std::size_t) { return t < t0 + 40.0 || t > t0 + 42.0; });
  e = solve(yaml(gap, dir_ + "/cluster.yaml"), "gap", warnings);
  EXPECT_NE(e.find("gap of 2."), std::string::npos) << e;
  EXPECT_NE(e.find("imu_gap.csv"), std::string::npos) << e;
}

TEST_F(SolveImuBadInput, ImuWithoutClusterIsAnError) {
  writeFile(testSubfolder("config") + "/solve.yaml", "");
  const std::string folder = testSubfolder("config");
  writeFile(folder + "/solve.yaml", "rover: " + dir_ + "/rover.obs\nbase: " + dir_ + "/base.obs\nnav: " + dir_ +
                                        "/brdc.nav\nbase_position: header\nimu: " + dir_ + "/imu.csv\n");
  try {
    io::readSolveConfig(folder + "/solve.yaml");
    ADD_FAILURE() << "imu without cluster accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("give both 'imu'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slipguard::test
