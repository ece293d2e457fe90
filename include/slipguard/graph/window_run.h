#pragma once
// `slipguard solve` with `mode: window`: the session streamed epoch by epoch through the sliding
// window (graph/window_smoother.h). Written into config.outputDir:
//   solution.pos         the head state of each epoch, appended (and flushed) as soon as that epoch
//                        is solved: the near-real-time answer;
//   solution_lagged.pos  each state as it leaves the window, smoothed over the window (the
//                        fixed-lag answer, window_s later);
//   slips.csv            the window's slip decisions (DESIGN.md columns);
//   ambiguities.csv      every arc (batch columns; its reference is its fixed class);
//   summary.json         counts and fix rates of both, per-epoch latency percentiles (from the
//                        epoch's records read to its head solution written), window statistics.
// Bad input found before the first epoch (a config, a header, a base position) throws before
// anything is written; bad epochs while streaming are skipped with counted warnings by the readers
// (a truncated last epoch, time going backwards), and the run goes on.
#include "slipguard/core/warnings.h"
#include "slipguard/graph/solve_run.h"
#include "slipguard/io/solve_config.h"

#include <iosfwd>

namespace slipguard::graph {

struct WindowRunOptions {
  bool realtime = false;        // pace the input at its own epoch rate
  std::ostream* live = nullptr; // one line per epoch (status, fix, sigma, latency), e.g. std::cout
};

SolveRunReport runWindowSolve(const io::SolveConfig& config, WarningLog& warnings, const WindowRunOptions& run = {});

}  // namespace slipguard::graph
