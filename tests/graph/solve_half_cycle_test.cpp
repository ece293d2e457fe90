// LLI bit 1 (half-cycle ambiguity not resolved) on real data: nagoya_static's rover with one GPS
// satellite's L1 carrier flagged from its first epoch to epoch 120 and off by half a cycle there,
// as a receiver that resolves the half cycle late gives it (it shifts the phase by the half when
// the flag clears). The flagged stretch is an arc of its own that stays float; the arc after it
// is fixed; nothing else changes.
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "slipguard/io/csv.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

namespace slipguard::test {
namespace {

struct AmbiguityRow {
  std::string sat, signal, start, fixed;
};

std::vector<AmbiguityRow> ambiguityRows(const std::string& path) {
  io::CsvReader csv(path);
  const std::size_t sat = csv.column("sat"), signal = csv.column("signal"), start = csv.column("start"),
                    fixed = csv.column("fixed_dd_cycles");
  std::vector<AmbiguityRow> rows;
  std::vector<std::string> f;
  while (csv.next(f)) rows.push_back({f[sat], f[signal], f[start], f[fixed]});
  return rows;
}

TEST(SolveHalfCycle, FlaggedStretchStaysFloatAndTheArcAfterItIsFixed) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string scratch = testSubfolder("input");
  gnss::RinexObsReader reader(dir + "/rover.obs");
  std::vector<gnss::ObservationEpoch> epochs;
  gnss::ObservationEpoch e;
  while (reader.next(e)) epochs.push_back(e);
  ASSERT_GT(epochs.size(), 200u);
  // The first GPS satellite with L1C in every epoch.
  std::string target;
  for (const auto& s : epochs.front().satellites) {
    if (s.sat.system != gnss::GnssSystem::Gps || !s.find("L1C")) continue;
    const bool always = std::all_of(epochs.begin(), epochs.end(), [&](const gnss::ObservationEpoch& x) {
      const auto* o = x.find(s.sat);
      return o && o->find("L1C");
    });
    if (always) {
      target = s.sat.toString();
      break;
    }
  }
  ASSERT_FALSE(target.empty());
  for (std::size_t k = 0; k < 120; ++k)
    for (auto& s : epochs[k].satellites)
      if (s.sat.toString() == target) {
        auto& v = s.values.at("L1C");
        v.value -= 0.5;
        v.lli |= 2;
      }
  {
    gnss::RinexObsWriter writer(scratch + "/rover_half.obs", reader.header(), "solve_half_cycle_test");
    for (const auto& x : epochs) writer.write(x);
    writer.close();
  }
  const std::string common = "base: " + dir + "/base.obs\nnav: [" + dir +
                             "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\nsystems: [G, E, C, J]\n";
  const io::SolveConfig clean = solveYaml("rover: " + dir + "/rover.obs\n" + common, "clean");
  const io::SolveConfig half = solveYaml("rover: " + scratch + "/rover_half.obs\n" + common, "half");
  const io::AccuracyScore a = scoreAgainstPoint(solutionOf(clean), nagoyaRoverTruth());
  const io::AccuracyScore b = scoreAgainstPoint(solutionOf(half), nagoyaRoverTruth());
  printScore("clean", a);
  printScore(target + " L1C half-cycle flagged to epoch 120", b);
  int flaggedArcs = 0, afterFixed = 0;
  for (const auto& r : ambiguityRows(half.outputDir + "/ambiguities.csv")) {
    if (r.sat != target || r.signal != "L1C") continue;
    std::cout << "  " << r.sat << " " << r.signal << " start " << r.start << " fixed '" << r.fixed << "'\n";
    if (r.start == "first") {
      ++flaggedArcs;
      EXPECT_TRUE(r.fixed.empty());  // float-only: the half cycle never reaches LAMBDA
    } else {
      EXPECT_EQ(r.start, "half_cycle");
      afterFixed += !r.fixed.empty();
    }
  }
  EXPECT_EQ(flaggedArcs, 1);
  EXPECT_EQ(afterFixed, 1);
  EXPECT_EQ(b.epochs, a.epochs);
  EXPECT_DOUBLE_EQ(b.fixRate, a.fixRate);
  EXPECT_NEAR(b.horizontalRms, a.horizontalRms, 0.3e-3);
  EXPECT_NEAR(b.verticalRms, a.verticalRms, 0.3e-3);
}

}  // namespace
}  // namespace slipguard::test
