// The window's per-epoch re-check of its holds (window_smoother.h step 5b) on sim_drive_a
// GNSS-only: no correct hold is released, and a slip repair forced one cycle off (a test hook;
// the rounding rule lets it through) is released while its arcs are still in the window, so it
// never reaches the marginalisation prior, and the other repairs stand.
#include "slipguard/graph/window_smoother.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <iostream>

namespace slipguard::test {
namespace {

struct WindowRun {
  std::vector<graph::EpochSolution> head;
  std::vector<graph::WindowSlip> slips;
  graph::WindowStatistics stats;
  bool releasedInWindow = true;  // every release happened while the hold's arc had its parameter
};

WindowRun runWindow(const std::string& dir, const std::string& name,
                    const std::function<void(int, int, double&)>& hook, const int* watchedArc) {
  const std::string scratch = testSubfolder(name);
  writeFile(scratch + "/solve.yaml", "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                         "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n");
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  const graph::Session session = graph::readSession(config, warnings);
  graph::WindowOptions options;
  options.smoother = graph::smootherOptions(config, session.interval);
  options.windowSeconds = config.windowSeconds;
  options.repairHook = hook;
  graph::WindowSmoother window(session, options);
  WindowRun run;
  for (const auto& e : session.epochs) {
    const std::size_t released = window.statistics().holdsReleased;
    run.head.push_back(window.add(e));
    if (window.statistics().holdsReleased > released && watchedArc && *watchedArc >= 0)
      run.releasedInWindow = run.releasedInWindow && window.inWindow(*watchedArc);
    window.marginalizeLeaving();
  }
  run.slips = window.slips();
  run.stats = window.statistics();
  return run;
}

TEST(WindowHoldRecheck, ForcedWrongRepairIsReleasedBeforeItReachesThePrior) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const WindowRun clean = runWindow(dir, "clean", {}, nullptr);
  int cleanRepaired = 0, cleanFixed = 0;
  for (const auto& s : clean.slips) cleanRepaired += s.decision.status == "repaired";
  for (const auto& e : clean.head) cleanFixed += e.quality == 1;
  EXPECT_EQ(clean.stats.holdsReleased, 0u);

  int corruptedArc = -1;
  const auto hook = [&](int arc, int, double& integer) {
    if (corruptedArc >= 0 || integer == 0.0) return;
    corruptedArc = arc;
    integer += 1.0;
  };
  const WindowRun forced = runWindow(dir, "forced", hook, &corruptedArc);
  ASSERT_GE(corruptedArc, 0);
  int repaired = 0, released = 0, fixed = 0;
  for (const auto& s : forced.slips) {
    repaired += s.decision.status == "repaired";
    released += s.decision.note == "released";
  }
  for (const auto& e : forced.head) fixed += e.quality == 1;
  std::cout << "window on sim_drive_a: " << cleanRepaired << " repairs, " << cleanFixed << " fixed epochs; one repair forced "
            << "a cycle off: " << forced.stats.holdsReleased << " hold(s) released (" << released << " repair), " << repaired
            << " repairs stand, " << fixed << " fixed epochs\n";
  EXPECT_GE(forced.stats.holdsReleased, 1u);
  EXPECT_EQ(released, 1);
  EXPECT_EQ(repaired, cleanRepaired - 1);
  EXPECT_TRUE(forced.releasedInWindow);
  EXPECT_GE(fixed, cleanFixed - 2);  // measured: the same 358
}

}  // namespace
}  // namespace slipguard::test
