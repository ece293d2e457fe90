// ambiguities_truth.csv: the simulator's true integer of every carrier, and the two things that
// rest on it: it follows slips_truth.csv (every slip and re-acquisition changes the rover's
// integer by its cycles, nothing else changes it), and the DD truth that `evaluate` computes
// for real static data from known positions (gnss/known_position_dd_truth.h) gives the
// simulator's own DD integers on a simulated static rover, noise, multipath and atmosphere on.
#include "sim_test_scenarios.h"
#include "test_support.h"

#include "slipguard/gnss/ephemeris_store.h"
#include "slipguard/gnss/known_position_dd_truth.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/io/ambiguity_scoring.h"
#include "slipguard/io/truth_file.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace slipguard::sim {
namespace {

std::vector<gnss::ObservationEpoch> readObs(const std::string& path) {
  gnss::RinexObsReader reader(path);
  std::vector<gnss::ObservationEpoch> epochs;
  for (gnss::ObservationEpoch e; reader.next(e);) epochs.push_back(e);
  return epochs;
}

TEST(AmbiguitiesTruth, ChangesExactlyAtTheSlipsAndReacquisitions) {
  const std::string dir = slipguard::test::scratchDir();
  const Scenario scenario = parseScenario(test::gnssDriveScenario(true, 300.0), dir + "/scenario.yaml");
  runSimulation(scenario, dir);
  const auto records = io::readAmbiguitiesTruthCsv(dir + "/ambiguities_truth.csv");
  const auto slips = io::readSlipsTruthCsv(dir + "/slips_truth.csv");
  const io::AmbiguityTruthTable table(records);
  // Every slip: the rover's integer after minus before is its cycles (a re-acquisition's too:
  // new - old).
  std::size_t injected = 0, reacquired = 0;
  for (const auto& s : slips) {
    const auto after = table.at("rover", s.sat, s.signal, s.time), before = table.at("rover", s.sat, s.signal, s.time - 0.5);
    ASSERT_TRUE(after && before) << s.sat << " " << s.signal << " at " << s.time.toString(3);
    EXPECT_EQ(*after - *before, s.cycles) << s.sat << " " << s.signal << " at " << s.time.toString(3);
    (s.kind == "injected" ? injected : reacquired)++;
  }
  // Nothing else: the rover's rows are its first acquisitions plus one per slip; the base, which
  // never slips, has one row per carrier.
  std::set<std::pair<std::string, std::string>> roverCarriers, baseCarriers;
  std::size_t roverRows = 0, baseRows = 0;
  for (const auto& r : records) {
    if (r.receiver == "rover") ++roverRows, roverCarriers.insert({r.sat, r.signal});
    else ++baseRows, baseCarriers.insert({r.sat, r.signal});
  }
  EXPECT_EQ(roverRows, roverCarriers.size() + slips.size());
  EXPECT_EQ(baseRows, baseCarriers.size());
  std::cout << "ambiguities_truth.csv: " << records.size() << " rows; " << injected << " injected slips, " << reacquired
            << " re-acquisitions\n";
  EXPECT_GT(injected, 10u);
  EXPECT_GT(reacquired, 20u);  // the tunnel's and the urban sector's
}

TEST(AmbiguitiesTruth, KnownPositionsGiveTheSimulatedDdIntegers) {
  const std::string dir = slipguard::test::scratchDir();
  std::string yaml = slipguard::test::readFile(slipguard::test::sourceDir() + "/data/sim_static.yaml");
  const auto at = yaml.find("duration_s: 600");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 15, "duration_s: 120");  // the first two minutes are enough
  const auto traj = yaml.find("{type: static, duration_s: 600}");
  ASSERT_NE(traj, std::string::npos);
  yaml.replace(traj, 31, "{type: static, duration_s: 120}");
  const Scenario scenario = parseScenario(yaml, dir + "/scenario.yaml");
  runSimulation(scenario, dir);
  const auto truthRows = io::readTruthCsv(dir + "/truth.csv");
  const gnss::NavigationData nav = gnss::readRinexNav(dir + "/brdc.nav");
  const gnss::EphemerisStore store(nav);
  const gnss::KnownPositionCarrierTruth known(readObs(dir + "/rover.obs"), readObs(dir + "/base.obs"), store,
                                              truthRows.front().position, scenario.base_ecef);
  const io::AmbiguityTruthTable table(io::readAmbiguitiesTruthCsv(dir + "/ambiguities_truth.csv"));
  // Every DD of every epoch against the first satellite of its system and signal.
  const auto rover = readObs(dir + "/rover.obs");
  std::size_t dds = 0, right = 0;
  double worstFraction = 0.0, sumSquares = 0.0;
  for (const auto& e : rover) {
    std::map<std::pair<char, std::string>, gnss::SatId> refOf;
    for (const auto& s : e.satellites)
      for (const auto& [code, v] : s.values) {
        if (code[0] != 'L') continue;
        const auto key = std::make_pair(s.sat.systemChar(), code);
        if (!refOf.count(key)) {
          refOf[key] = s.sat;
          continue;
        }
        const gnss::SatId& ref = refOf[key];
        const auto median = known.ddMedian(s.sat, code, code, ref, code, code, e.time, e.time);
        ASSERT_TRUE(median) << s.sat.toString() << " " << code;
        const auto a = table.singleDifference(s.sat.toString(), code, code, e.time);
        const auto r = table.singleDifference(ref.toString(), code, code, e.time);
        ASSERT_TRUE(a && r);
        ++dds;
        right += std::lround(*median) == *a - *r;
        const double off = *median - static_cast<double>(*a - *r);
        worstFraction = std::max(worstFraction, std::abs(off));
        sumSquares += off * off;
      }
  }
  std::cout << dds << " DDs of single epochs from known positions: " << right << " give the simulated integer, worst "
            << worstFraction << " cycles off it, rms " << std::sqrt(sumSquares / static_cast<double>(dds)) << "\n";
  EXPECT_GT(dds, 2000u);
  EXPECT_EQ(right, dds);
  // One epoch's noise and multipath, 5 m from the base: measured worst 0.13 cycles (so a single
  // epoch can miss evaluate's 0.1-cycle test; it takes the median over the arcs' shared epochs).
  EXPECT_LT(worstFraction, 0.2);
}

}  // namespace
}  // namespace slipguard::sim
