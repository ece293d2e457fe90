// The batch's checks of its own integer decisions, shown by forcing wrong integers into them
// (test hooks) on sim_drive_a GNSS-only: the slip stage's per-block cost check undoes a merge at
// a wrong integer and keeps the block's other repairs; the hold check releases a wrong DD from
// the fixed set, and the epochs that observe it are not called fixed.
#include "slipguard/graph/batch_smoother.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <iostream>

namespace slipguard::test {
namespace {

std::string keyOf(const graph::SlipDecisionRecord& d) { return d.time.toString(1) + " " + d.sat.toString() + " " + d.signal; }

TEST(SlipCostCheck, WrongIntegersForcedIntoTheRepairsAreUndoneAndTheRestKept) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  BatchSetup clean = simDriveABatch(dir, "clean"), forced = simDriveABatch(dir, "forced");
  std::unique_ptr<graph::SessionProblem> a, b;
  const graph::SmootherResult ra = graph::runBatchSmoother(clean.session, a, clean.options);
  ASSERT_TRUE(ra.slips.costCheckPassed);
  EXPECT_EQ(ra.slips.mergesUndone, 0);
  std::map<std::string, long long> repaired;
  for (const auto& d : ra.slips.decisions)
    if (d.repairedCycles) repaired[keyOf(d)] = *d.repairedCycles;
  ASSERT_GE(repaired.size(), 20u);

  // One cycle added to two repairs of different satellites (not a tunnel cluster's pivot).
  std::vector<int> corrupted;  // the arcs after the corrupted breaks
  forced.options.slips.afterValidation = [&](std::vector<graph::ArcJump>& jumps) {
    for (auto& j : jumps) {
      if (corrupted.size() == 2) break;
      if (!j.integer || *j.integer == 0 || j.commonShift) continue;
      corrupted.push_back(j.after);
      *j.integer += 1;
    }
  };
  const graph::SmootherResult rb = graph::runBatchSmoother(forced.session, b, forced.options);
  ASSERT_EQ(corrupted.size(), 2u);
  EXPECT_FALSE(rb.slips.costCheckPassed);
  int undone = 0, kept = 0, lost = 0;
  for (const auto& d : rb.slips.decisions) {
    if (d.note == "cost_check") {
      ++undone;
      EXPECT_EQ(d.status, "new_arc");
      continue;
    }
    const auto it = repaired.find(keyOf(d));
    if (it == repaired.end()) continue;
    if (d.repairedCycles && *d.repairedCycles == it->second) ++kept;
    else ++lost;
  }
  std::cout << repaired.size() << " repairs; two forced one cycle off: " << undone << " undone by the cost check, "
            << kept << " others kept, " << lost << " lost; rounds of merged solves: " << rb.slips.blocksFailingCostCheck
            << " failing block checks\n";
  EXPECT_EQ(undone, 2);
  EXPECT_EQ(rb.slips.mergesUndone, 2);
  EXPECT_EQ(kept, static_cast<int>(repaired.size()) - 2);
  EXPECT_EQ(lost, 0);
  // The final solution is as fixed as without the wrong integers (the two new arcs fix on their own).
  EXPECT_EQ(graph::countEpochs(rb.epochs).fixed, graph::countEpochs(ra.epochs).fixed);
}

TEST(HoldCheck, WrongIntegerForcedIntoTheFixedSetIsReleasedAndItsEpochsAreNotFixed) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  BatchSetup clean = simDriveABatch(dir, "clean"), forced = simDriveABatch(dir, "forced");
  std::unique_ptr<graph::SessionProblem> a, b;
  const graph::SmootherResult ra = graph::runBatchSmoother(clean.session, a, clean.options);
  ASSERT_TRUE(ra.holds.passed);
  EXPECT_EQ(ra.holds.released, 0);
  std::size_t fixedClean = 0;
  for (const auto& dd : ra.fixing.dds) fixedClean += dd.fixed.has_value();

  int corruptedArc = -1;
  // A DD whose arc spans part of the session (b is the problem being solved when the hook runs).
  forced.options.afterFixing = [&](graph::AmbiguityFixing& fixing) {
    for (auto& dd : fixing.dds) {
      if (!dd.fixed || corruptedArc >= 0) continue;
      const int span = b->arcs()[dd.arc].lastEpoch - b->arcs()[dd.arc].firstEpoch + 1;
      if (span < 40 || span > 150) continue;
      corruptedArc = dd.arc;
      *dd.fixed += 1;
    }
  };
  const graph::SmootherResult rb = graph::runBatchSmoother(forced.session, b, forced.options);
  ASSERT_GE(corruptedArc, 0);
  const graph::AmbiguityArc& arc = b->arcs()[corruptedArc];
  std::size_t fixedForced = 0, released = 0;
  for (const auto& dd : rb.fixing.dds) {
    fixedForced += dd.fixed.has_value();
    released += dd.released;
    if (dd.arc == corruptedArc) {
      EXPECT_TRUE(dd.released);
      EXPECT_FALSE(dd.fixed.has_value());
    }
  }
  int touchedFixed = 0, otherChanged = 0;
  for (std::size_t k = 0; k < rb.epochs.size(); ++k) {
    const bool touched = static_cast<int>(k) >= arc.firstEpoch && static_cast<int>(k) <= arc.lastEpoch;
    if (touched) touchedFixed += rb.epochs[k].quality == 1;
    else otherChanged += rb.epochs[k].quality != ra.epochs[k].quality;
  }
  std::cout << fixedClean << " DDs fixed; one forced a cycle off (" << arc.sat.toString() << " " << arc.code << ", epochs "
            << arc.firstEpoch << "-" << arc.lastEpoch << "): " << released << " released in " << rb.holds.rounds
            << " checks, " << fixedForced << " still held; epochs in its span fixed: " << touchedFixed
            << ", other epochs changed: " << otherChanged << "\n";
  EXPECT_FALSE(rb.holds.passed);
  EXPECT_EQ(released, 1u);
  EXPECT_EQ(fixedForced, fixedClean - 1);
  EXPECT_EQ(touchedFixed, 0);
  EXPECT_EQ(otherChanged, 0);
}

}  // namespace
}  // namespace slipguard::test
