// The sliding window's IMU read as the epochs advance (graph/imu_stream.h) on sim_drive_a: it
// keeps only the stretch the window needs, a look-up outside it is an internal error, and bad
// input while streaming (a log that stops mid-session, time going backwards, a cut-off last
// row) is counted and the run goes on.
#include "slipguard/core/error.h"
#include "slipguard/graph/imu_stream.h"
#include "slipguard/graph/window_run.h"
#include "slipguard/imu/imu_log.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>

namespace slipguard::test {
namespace {

constexpr double kImuStart = 1403252700.0;  // gpst of sim_drive_a's first IMU row

std::string simYaml(const std::string& dir, const std::string& imu) {
  return "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir + "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\nimu: " +
         imu + "\ncluster: " + dir + "/cluster.yaml\nmode: window\n";
}

// sim_drive_a's imu.csv with each data line passed through `edit` (which writes what it keeps).
std::string editedLog(const std::string& dir, const std::string& scratch,
                      const std::function<void(std::ostream&, const std::string&, double)>& edit) {
  std::ifstream in(dir + "/imu.csv");
  const std::string path = scratch + "/imu.csv";
  std::ofstream out(path);
  for (std::string line; std::getline(in, line);) {
    const bool sample = !line.empty() && std::isdigit(static_cast<unsigned char>(line[0]));
    if (!sample) {
      out << line << "\n";
      continue;
    }
    edit(out, line, std::stod(line.substr(0, line.find(','))) - kImuStart);
  }
  return path;
}

void expectFixedAndRight(const io::SolveConfig& config, const std::string& dir, std::size_t epochs) {
  const auto head = scoreAgainstTruth(solutionOf(config), io::readTruthCsv(dir + "/truth.csv"));
  std::cout << head.epochs << " epochs, fix " << 100.0 * head.fixRate << " %, h rms " << head.horizontalRms * 1e3 << " mm\n";
  EXPECT_EQ(head.epochs, epochs);
  EXPECT_GE(head.fixRate, 0.99);
  EXPECT_EQ(head.wrongFixRate, 0.0);
  EXPECT_LT(head.horizontalRms, 0.0042);
}

TEST(WindowImuStream, KeepsOnlyWhatTheWindowNeedsAndRefusesTheRest) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string scratch = testSubfolder("stream");
  writeFile(scratch + "/solve.yaml", simYaml(dir, dir + "/imu.csv"));
  WarningLog warnings;
  warnings.setSink(nullptr);
  graph::ImuStream stream(io::readSolveConfig(scratch + "/solve.yaml"), warnings);
  const GpsTime t0 = stream.first();
  // The first fused epoch is 700.01 (the first row is at 700.000045), held back one interval.
  EXPECT_NEAR(t0 - GpsTime::parse("1403252700.0"), 0.0, 1e-6);
  stream.advanceTo(t0 + 190.0);
  stream.release(t0 + 190.0);
  stream.advanceTo(t0 + 200.0);
  EXPECT_GT(stream.session().samples.back().t - (t0 + 200.0), 0.0);
  // From 189 s (the margin) to 200 s and at most the chunk and the fusion's settling beyond.
  EXPECT_LE(stream.keptSamples(), 1100u + 250u);
  EXPECT_GE(stream.keptSamples(), 1100u);
  const graph::ImuSession& imu = stream.session();
  EXPECT_NO_THROW(imu.samplesOver(t0 + 189.5, t0 + 200.0));
  EXPECT_NO_THROW(imu.nearest(t0 + 195.0));
  EXPECT_THROW(imu.samplesOver(t0 + 150.0, t0 + 151.0), std::logic_error);  // released
  EXPECT_THROW(imu.nearest(t0 + 250.0), std::logic_error);                   // not read yet
  EXPECT_FALSE(stream.ended());
  EXPECT_THROW(stream.last(), std::logic_error);
  stream.advanceTo(t0 + 1e4);
  EXPECT_TRUE(stream.ended());
  EXPECT_TRUE(stream.inside(t0 + 300.0));
  EXPECT_FALSE(stream.inside(t0 + 400.0));
}

// The IMU log stops 250 s into the drive: the GNSS epochs after its end are counted
// (gnss_epoch_outside_imu_span) and not solved, as in the batch; the run does not fail.
// Measured: 115 epochs outside, 243 solved (and the 10 IMU-only states of the outages).
TEST(WindowImuStream, ALogThatStopsMidSessionIsCountedAndTheRunGoesOn) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string scratch = testSubfolder("stops");
  const std::string log = editedLog(dir, scratch, [](std::ostream& out, const std::string& line, double t) {
    if (t < 250.0) out << line << "\n";
  });
  writeFile(scratch + "/solve.yaml", simYaml(dir, log) + "output_dir: " + scratch + "/out\n");
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  graph::runSolve(config, warnings);
  EXPECT_EQ(warnings.count(graph::kWarnOutsideImuSpan), 115u);
  EXPECT_EQ(summaryNumber(summaryOf(config), graph::kWarnOutsideImuSpan), 115.0);
  expectFixedAndRight(config, dir, 243u);
}

// Every 1000th row written again 8 rows later (its IMU's time goes backwards there), and a last
// row cut off mid-line: both skipped and counted, the solution as without them.
TEST(WindowImuStream, TimeGoingBackwardsAndACutOffLastRowAreCounted) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string scratch = testSubfolder("backwards");
  std::size_t row = 0, repeated = 0;
  std::string held;
  const std::string log = editedLog(dir, scratch, [&](std::ostream& out, const std::string& line, double) {
    out << line << "\n";
    ++row;
    if (!held.empty() && row % 1000 == 8) out << held << "\n", held.clear(), ++repeated;
    if (row % 1000 == 0) held = line;
  });
  std::ofstream(log, std::ios::app) << "1403253068.000000,0,-23,27\n";
  writeFile(scratch + "/solve.yaml", simYaml(dir, log) + "output_dir: " + scratch + "/out\n");
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  graph::runSolve(config, warnings);
  EXPECT_GT(repeated, 100u);
  EXPECT_EQ(warnings.count(imu::kWarnTimeBackwards), repeated);
  EXPECT_EQ(warnings.count(imu::kWarnTruncatedLastRow), 1u);
  EXPECT_EQ(summaryNumber(summaryOf(config), imu::kWarnTruncatedLastRow), 1.0);
  expectFixedAndRight(config, dir, 358u);
}

}  // namespace
}  // namespace slipguard::test
