// The chunked batch (graph/chunked_run.h) against the whole batch on the project's simulator:
// data/sim_drive_long.yaml, a 15-minute drive with 41 slips and two whole-sky overpasses, solved
// whole and as 4 chunks of 300 s overlapping by 60 s. Measured (GNSS-only / with the 4 IMUs):
// both fix 897 of 897 epochs; fixed positions at most 0.37 / 0.37 mm apart (states.csv rounds
// to 0.1 mm); every fixed DD of both right against the simulator's integers (whole 36 of 36 /
// 36 of 36, chunked 49 of 49 / 39 of 39: the overpass at 252 s lies in the first overlap, where
// chunk 0 keeps new arcs that the whole batch repairs, so there are more arcs and more DDs); the
// 19 / 39 arcs both have with the same span and the same reference hold the same integer; the
// slip score is the same (33 detected, 33 repaired exactly, 19 false alarms all rejected).
// Neighbouring chunks compared 66, 32, 34 / 57, 32, 34 integer differences, none disagreeing.
// Bad input: a 400 s gap (longer than a chunk) is a counted warning and the chunks start again at
// the data; an IMU log that ends early drops the epochs after it (counted).
#include "slipguard/core/error.h"
#include "slipguard/graph/chunk_arcs.h"
#include "slipguard/graph/chunked_run.h"
#include "slipguard/io/ambiguity_scoring.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"
#include "solve_test_support.h"
#include "states_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <tuple>

namespace slipguard::test {
namespace {

// The drive, simulated into the running test's own scratch folder (ctest runs the tests of this
// suite in parallel processes: one shared folder would be removed under another's feet).
std::string simulatedDrive() {
  const std::string d = testSubfolder("sim");
  sim::runSimulation(sim::loadScenario(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive_long.yaml"), d);
  return d;
}

std::string inputsOf(const std::string& sim) {
  return "rover: " + sim + "/rover.obs\nbase: " + sim + "/base.obs\nnav: [" + sim +
         "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n";
}

io::AmbiguityScore ddScore(const io::SolveConfig& config, const std::string& sim) {
  static std::map<std::string, std::unique_ptr<io::AmbiguityTruthTable>> tables;
  auto& table = tables[sim];
  if (!table) table = std::make_unique<io::AmbiguityTruthTable>(io::readAmbiguitiesTruthCsv(sim + "/ambiguities_truth.csv"));
  const auto rows = io::readAmbiguitiesCsv(config.outputDir + "/ambiguities.csv");
  return io::scoreFixedDds(rows, io::simulatedDdTruth(*table, io::commonShifts(io::readSlipsCsv(config.outputDir + "/slips.csv"), *table, rows)));
}

// Arcs both files have with the same span and a reference of the same span: their integers.
struct SharedArcs {
  std::size_t compared = 0, equal = 0;
};
SharedArcs sharedArcIntegers(const io::SolveConfig& a, const io::SolveConfig& b) {
  using Key = std::tuple<std::string, std::string, std::string, std::string>;
  auto read = [](const io::SolveConfig& c) {
    const auto rows = io::readAmbiguitiesCsv(c.outputDir + "/ambiguities.csv");
    std::map<int, Key> keyOf;
    for (const auto& r : rows) keyOf[r.arc] = {r.sat, r.signal, r.first.toString(), r.last.toString()};
    std::map<Key, std::pair<Key, std::optional<long>>> out;
    for (const auto& r : rows) out[keyOf.at(r.arc)] = {keyOf.at(r.refArc), r.fixedDd};
    return out;
  };
  const auto x = read(a), y = read(b);
  SharedArcs s;
  for (const auto& [key, value] : x) {
    const auto it = y.find(key);
    if (it == y.end() || it->second.first != value.first || !value.second || !it->second.second) continue;
    ++s.compared;
    s.equal += *value.second == *it->second.second;
  }
  return s;
}

// The largest distance between the fixed positions of epochs both fixed, and how many.
std::pair<double, std::size_t> fixedPositionDifference(const io::SolveConfig& a, const io::SolveConfig& b) {
  std::map<long long, StateRow> rows;
  for (const auto& r : readStatesCsv(a.outputDir + "/states.csv")) rows[std::llround(r.at("gpst"))] = r;
  double worst = 0;
  std::size_t both = 0;
  for (const auto& r : readStatesCsv(b.outputDir + "/states.csv")) {
    const auto it = rows.find(std::llround(r.at("gpst")));
    if (it == rows.end() || r.at("q") != 1 || it->second.at("q") != 1) continue;
    ++both;
    const double d = std::sqrt(std::pow(r.at("x") - it->second.at("x"), 2) + std::pow(r.at("y") - it->second.at("y"), 2) +
                               std::pow(r.at("z") - it->second.at("z"), 2));
    worst = std::max(worst, d);
  }
  return {worst, both};
}

void compareChunkedWithWhole(const std::string& extra, std::size_t minChunkedDds) {
  const std::string sim = simulatedDrive();
  graph::SolveRunReport whole, chunked;
  const auto wholeConfig = solveYaml(inputsOf(sim) + extra + "chunk_s: 100000\n", "whole", &whole);
  const auto chunkedConfig = solveYaml(inputsOf(sim) + extra + "chunk_s: 300\noverlap_s: 60\n", "chunked", &chunked);
  const std::string summary = summaryOf(chunkedConfig);
  EXPECT_EQ(summaryOf(wholeConfig).find("\"chunks\""), std::string::npos);
  // 4 chunks: 0-300, 240-540, 480-780 and the last 720-900 (its 180 s tail is not a chunk of its own).
  EXPECT_EQ(summaryNumber(summary, "rejoined_chunks"), 0);
  std::size_t chunks = 0;
  for (auto at = summary.find("\"index\""); at != std::string::npos; at = summary.find("\"index\"", at + 1)) ++chunks;
  EXPECT_EQ(chunks, 4u);
  // Each chunk after the first compared integer differences with the one before; none differ.
  const std::regex compared("\"integers_compared\":([0-9]+)"), disagreeing("\"integers_disagreeing\":([0-9]+)");
  std::vector<int> comparedPerChunk;
  for (std::sregex_iterator it(summary.begin(), summary.end(), compared), e; it != e; ++it) comparedPerChunk.push_back(std::stoi((*it)[1]));
  ASSERT_EQ(comparedPerChunk.size(), 4u) << summary;
  EXPECT_EQ(comparedPerChunk[0], 0);
  for (std::size_t k = 1; k < 4; ++k) EXPECT_GE(comparedPerChunk[k], 25) << "chunk " << k;
  for (std::sregex_iterator it(summary.begin(), summary.end(), disagreeing), e; it != e; ++it) EXPECT_EQ((*it)[1], "0");

  // Fix rate equal, epochs equal.
  EXPECT_EQ(whole.epochs, chunked.epochs);
  EXPECT_EQ(whole.fixedEpochs, chunked.fixedEpochs);
  EXPECT_EQ(chunked.fixedEpochs, 897u);
  const auto [worst, both] = fixedPositionDifference(wholeConfig, chunkedConfig);
  std::cout << "fixed epochs in both " << both << ", fixed positions at most " << 1e3 * worst << " mm apart\n";
  EXPECT_EQ(both, 897u);
  EXPECT_LT(worst, 1e-3);

  // Integers: every fixed DD right in both; the arcs both have, the same integers.
  const io::AmbiguityScore w = ddScore(wholeConfig, sim), c = ddScore(chunkedConfig, sim);
  std::cout << "fixed DDs whole " << w.fixedDd << " (" << w.wrong << " wrong), chunked " << c.fixedDd << " (" << c.wrong
            << " wrong)\n";
  EXPECT_EQ(w.wrong, 0u);
  EXPECT_EQ(c.wrong, 0u);
  EXPECT_EQ(c.unknown, 0u);
  EXPECT_GE(w.fixedDd, 34u);
  EXPECT_GE(c.fixedDd, minChunkedDds);
  const SharedArcs shared = sharedArcIntegers(wholeConfig, chunkedConfig);
  std::cout << "arcs of the same span and reference in both: " << shared.compared << ", same integer " << shared.equal << "\n";
  EXPECT_GE(shared.compared, 15u);
  EXPECT_EQ(shared.equal, shared.compared);

  // The same slips found and repaired.
  const io::SlipScore ws = slipScoreOf(wholeConfig, sim + "/slips_truth.csv"),
                      cs = slipScoreOf(chunkedConfig, sim + "/slips_truth.csv");
  std::cout << "whole: " << describe(ws) << "\nchunked: " << describe(cs) << "\n";
  EXPECT_EQ(ws.detected, cs.detected);
  EXPECT_EQ(ws.repairedExact, cs.repairedExact);
}

TEST(SolveChunked, GnssOnlyDriveMatchesTheWholeBatch) { compareChunkedWithWhole("", 45); }

TEST(SolveChunked, ImuDriveMatchesTheWholeBatch) {
  const std::string sim = simulatedDrive();
  compareChunkedWithWhole("imu: " + sim + "/imu.csv\ncluster: " + sim + "/cluster.yaml\n", 36);
}

// A 400 s outage of every satellite (longer than a 300 s chunk): counted warnings, the chunks go
// on from the data, every epoch with data is solved once.
TEST(SolveChunked, GapLongerThanAChunkIsACountedWarning) {
  std::string text = readFile(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive_long.yaml");
  const auto at = text.find("outages:");
  const auto end = text.find("slips:");
  ASSERT_NE(at, std::string::npos);
  text = text.substr(0, at) + "outages:\n  - {start_s: 330, duration_s: 400, label: long gap}\n\n" + text.substr(end);
  const std::string sim = testSubfolder("sim");
  sim::runSimulation(sim::parseScenario(text, "sim_drive_long with a gap"), sim);
  const std::string dir = testSubfolder("solve");
  writeFile(dir + "/solve.yaml", inputsOf(sim) + "chunk_s: 300\noverlap_s: 60\n");
  const io::SolveConfig config = io::readSolveConfig(dir + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  const graph::SolveRunReport report = graph::runSolve(config, warnings);
  EXPECT_EQ(warnings.counts().count(graph::kWarnChunkWithoutData), 1u);
  EXPECT_EQ(report.epochs, solutionOf(config).size());
  EXPECT_EQ(report.epochs, 901u - 400u);  // the overpasses replaced by the gap
  EXPECT_EQ(report.fixedEpochs, report.epochs);
}

// An IMU log that stops early (cut at 700 s of the 900 s drive): the GNSS epochs after it are
// dropped with the whole batch's counted warning as they are read, and the chunks cover the rest.
TEST(SolveChunked, ImuLogEndingEarlyDropsTheEpochsAfterIt) {
  const std::string sim = simulatedDrive();
  const std::string dir = testSubfolder("solve");
  {
    std::ifstream in(sim + "/imu.csv");
    std::ofstream out(dir + "/imu_short.csv");
    double first = -1;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#' || line.rfind("gpst", 0) == 0) {
        out << line << '\n';
        continue;
      }
      const double t = std::stod(line.substr(0, line.find(',')));
      if (first < 0) first = t;
      if (t - first > 700.0) break;
      out << line << '\n';
    }
  }
  writeFile(dir + "/solve.yaml", inputsOf(sim) + "imu: " + dir + "/imu_short.csv\ncluster: " + sim +
                                     "/cluster.yaml\nchunk_s: 300\noverlap_s: 60\n");
  const io::SolveConfig config = io::readSolveConfig(dir + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  const graph::SolveRunReport report = graph::runSolve(config, warnings);
  const std::size_t dropped = warnings.counts().at(graph::kWarnOutsideImuSpan);
  std::cout << "epochs solved " << report.epochs << " (" << report.bridgedEpochs << " IMU-only), fixed "
            << report.fixedEpochs << ", dropped " << dropped << "\n";
  EXPECT_EQ(dropped, 200u);  // the rover epochs from 701 s to 900 s
  EXPECT_EQ(report.epochs, solutionOf(config).size());
  EXPECT_EQ(report.epochs - report.bridgedEpochs, 897u - dropped);
  EXPECT_EQ(report.fixedEpochs, report.epochs - report.bridgedEpochs);
}

// Chunks that disagree: the test hook adds a cycle to one fixed integer that chunk 2 shares with
// chunk 1; the two are read again as one span and solved as one, which replaces both (a counted
// warning, rejoined_chunks 1, 3 chunks listed); the outputs stay right.
TEST(SolveChunked, DisagreeingChunksAreSolvedAgainAsOne) {
  const std::string sim = simulatedDrive();
  const std::string dir = testSubfolder("solve");
  writeFile(dir + "/solve.yaml", inputsOf(sim) + "chunk_s: 300\noverlap_s: 60\n");
  const io::SolveConfig config = io::readSolveConfig(dir + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  graph::SessionReader reader(config, warnings);
  std::deque<graph::SessionEpoch> epochs;
  ASSERT_FALSE(graph::readFirstChunk(reader, config, epochs));
  graph::ChunkedRunHooks hooks;
  int changed = 0;
  hooks.afterMatching = [&](int chunk, std::vector<graph::ArcPiece>& pieces) {
    if (chunk != 2) return;
    for (auto& p : pieces)
      if (p.previousPiece >= 0 && p.fixedDd && p.ref != p.arc && changed == 0) *p.fixedDd += 1, ++changed;
  };
  const graph::SolveRunReport report = graph::runChunkedSolve(reader, std::move(epochs), nullptr, config, warnings, {}, hooks);
  EXPECT_EQ(changed, 1);
  EXPECT_EQ(warnings.counts().at(graph::kWarnChunksDisagree), 1u);
  const std::string summary = summaryOf(config);
  EXPECT_EQ(summaryNumber(summary, "rejoined_chunks"), 1);
  EXPECT_NE(summary.find("\"joined\":true"), std::string::npos) << summary;
  std::size_t chunks = 0;
  for (auto at = summary.find("\"index\""); at != std::string::npos; at = summary.find("\"index\"", at + 1)) ++chunks;
  EXPECT_EQ(chunks, 3u);
  EXPECT_EQ(report.epochs, 897u);
  EXPECT_EQ(report.fixedEpochs, 897u);
  EXPECT_EQ(solutionOf(config).size(), 897u);
  const io::AmbiguityScore dd = ddScore(config, sim);
  std::cout << "after the joined solve: fixed DDs " << dd.fixedDd << ", wrong " << dd.wrong << "\n";
  EXPECT_EQ(dd.wrong, 0u);
  EXPECT_EQ(dd.unknown, 0u);
  EXPECT_GE(dd.fixedDd, 40u);
}

// Unit: chunk_s left out is 1800 epochs of the rover's interval (a 1 h GEONET file at 30 s stays
// whole), overlap_s a sixth of the chunk; an overlap not shorter than the chunk is an error.
TEST(ChunkPlan, DefaultsFollowTheInterval) {
  io::SolveConfig c;
  c.path = "solve.yaml";
  EXPECT_DOUBLE_EQ(graph::withChunkPlan(c, 1.0).chunkSeconds, 1800.0);
  EXPECT_DOUBLE_EQ(graph::withChunkPlan(c, 1.0).overlapSeconds, 300.0);
  EXPECT_DOUBLE_EQ(graph::withChunkPlan(c, 0.1).chunkSeconds, 180.0);
  EXPECT_DOUBLE_EQ(graph::withChunkPlan(c, 30.0).chunkSeconds, 54000.0);
  EXPECT_DOUBLE_EQ(graph::wholeSessionLimit(graph::withChunkPlan(c, 1.0)), 1800.0 + 750.0);
  c.chunkSeconds = 600;
  EXPECT_DOUBLE_EQ(graph::withChunkPlan(c, 0.1).overlapSeconds, 100.0);
  c.chunkSeconds = 0;
  c.overlapSeconds = 200;
  try {
    graph::withChunkPlan(c, 0.1);
    ADD_FAILURE() << "an overlap of 200 s in a chunk of 180 s was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'overlap_s' (200"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("solve.yaml"), std::string::npos) << e.what();
  }
}

// Unit: pieces continue across chunks with the offset of the repairs before their common epoch,
// and a changed integer difference is found.
TEST(ChunkArcs, OffsetsCarryRepairsAndDisagreementsAreFound) {
  const GpsTime t0 = GpsTime::fromWeekSow(2320, 100000);
  auto piece = [&](int arc, int prn, double first, double last, int ref, long long dd) {
    graph::ArcPiece p;
    p.arc = arc;
    p.sat = gnss::SatId{gnss::GnssSystem::Gps, prn};
    p.code = p.baseCode = "L1C";
    p.first = t0 + first;
    p.last = t0 + last;
    p.ref = ref;
    p.fixed = true;
    p.fixedDd = dd;
    return p;
  };
  // Previous chunk 0-300 s: G01 the reference, G02 repaired by +5 at 100 s, G03.
  std::vector<graph::ArcPiece> previous{piece(0, 1, 0, 300, 0, 0), piece(1, 2, 0, 300, 0, 7), piece(2, 3, 0, 300, 0, -3)};
  previous[1].repairs.push_back({t0 + 100.0, 5});
  int sessionArcs = 0;
  graph::matchPieces({}, previous, sessionArcs);
  EXPECT_EQ(sessionArcs, 3);
  // Next chunk 240-540 s: the same carriers from 240 s (G02's integer there is 7 + 5), and G04 new.
  std::vector<graph::ArcPiece> next{piece(0, 1, 240, 540, 0, 0), piece(1, 2, 240, 540, 0, 12), piece(2, 3, 240, 540, 0, -3),
                                    piece(3, 4, 260, 540, 0, 9)};
  graph::matchPieces(previous, next, sessionArcs);
  EXPECT_EQ(next[1].sessionArc, previous[1].sessionArc);
  EXPECT_EQ(next[1].offset, 5);
  EXPECT_EQ(next[3].sessionArc, 3);
  EXPECT_EQ(next[3].previousPiece, -1);
  graph::ChunkAgreement agree = graph::compareIntegers(previous, next);
  EXPECT_EQ(agree.shared, 3u);
  EXPECT_EQ(agree.compared, 2u);
  EXPECT_EQ(agree.disagreeing, 0u);
  next[2].fixedDd = -2;  // G03 one cycle off in the later chunk
  agree = graph::compareIntegers(previous, next);
  EXPECT_EQ(agree.disagreeing, 1u);
  ASSERT_EQ(agree.examples.size(), 1u);
  EXPECT_NE(agree.examples[0].find("G03"), std::string::npos);
}

}  // namespace
}  // namespace slipguard::test
