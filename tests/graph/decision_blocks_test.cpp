// The batch's integer decisions in time blocks (time_blocks.h) on sim_drive_a GNSS-only, whose
// 5 minutes fit in one block by default: cut into many small blocks, the ambiguity fixing and
// the slip stage's jump decisions give the same integers where both decide, nearly as many of
// them, and the same fixed epochs.
#include "slipguard/graph/ambiguity_fixing.h"
#include "slipguard/graph/batch_smoother.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <iostream>

namespace slipguard::test {
namespace {

TEST(DecisionBlocks, AmbiguityFixingInSmallBlocksGivesTheSameIntegers) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  BatchSetup f = simDriveABatch(dir, "fixing");
  graph::SessionProblem problem(f.session, f.options.problem);
  problem.setRobust(false);
  problem.solve();
  problem.setRobust(true);
  problem.solve();
  const graph::AmbiguityFixing whole = graph::resolveBatchAmbiguities(problem, f.options.resolution);
  const graph::AmbiguityFixing blocks = graph::resolveBatchAmbiguities(problem, f.options.resolution, 20);
  ASSERT_EQ(whole.dds.size(), blocks.dds.size());
  int fixedWhole = 0, fixedBlocks = 0, both = 0;
  for (std::size_t i = 0; i < whole.dds.size(); ++i) {
    EXPECT_NEAR(whole.dds[i].sigma, blocks.dds[i].sigma, 1e-9);  // the same marginal covariance
    fixedWhole += whole.dds[i].fixed.has_value();
    fixedBlocks += blocks.dds[i].fixed.has_value();
    if (whole.dds[i].fixed && blocks.dds[i].fixed) {
      ++both;
      EXPECT_EQ(*whole.dds[i].fixed, *blocks.dds[i].fixed) << "dd " << i;
    }
  }
  std::cout << whole.dds.size() << " DDs: one block fixes " << fixedWhole << ", " << blocks.decisionBlocks
            << " blocks of <= 20 fix " << fixedBlocks << " (" << both << " both)\n";
  EXPECT_EQ(whole.decisionBlocks, 1);
  EXPECT_GE(blocks.decisionBlocks, static_cast<int>(whole.dds.size() / 20));
  EXPECT_NEAR(fixedWhole, 192, 3);   // measured: 192 of 196
  EXPECT_NEAR(fixedBlocks, 186, 3);  // measured: 186, 182 of them fixed in both
}

TEST(DecisionBlocks, SlipJumpsInSmallBlocksRepairTheSame) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  BatchSetup whole = simDriveABatch(dir, "slips_whole"), blocks = simDriveABatch(dir, "slips_blocks");
  blocks.options.slips.maxJumpsPerDecision = 10;
  std::unique_ptr<graph::SessionProblem> a, b;
  const graph::SmootherResult ra = graph::runBatchSmoother(whole.session, a, whole.options);
  const graph::SmootherResult rb = graph::runBatchSmoother(blocks.session, b, blocks.options);
  std::map<std::string, long long> repairedWhole;
  auto key = [](const graph::SlipDecisionRecord& d) { return d.time.toString(1) + " " + d.sat.toString() + " " + d.signal; };
  for (const auto& d : ra.slips.decisions)
    if (d.repairedCycles) repairedWhole[key(d)] = *d.repairedCycles;
  int same = 0, different = 0;
  for (const auto& d : rb.slips.decisions)
    if (d.repairedCycles && repairedWhole.count(key(d))) (repairedWhole[key(d)] == *d.repairedCycles ? same : different)++;
  const auto ca = graph::countEpochs(ra.epochs), cb = graph::countEpochs(rb.epochs);
  std::cout << "slips: one block repairs " << ra.slips.repaired << ", blocks of <= 10 repair " << rb.slips.repaired << " ("
            << same << " the same, " << different << " differently); fixed epochs " << ca.fixed << " / " << cb.fixed << "\n";
  EXPECT_EQ(different, 0);
  EXPECT_GE(rb.slips.repaired + 2, ra.slips.repaired);  // measured: 143 and 143
  EXPECT_GE(cb.fixed + 2, ca.fixed);                    // measured: 358 and 358
}

}  // namespace
}  // namespace slipguard::test
