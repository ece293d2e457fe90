#pragma once
// Slip candidates from the carrier residuals of a solved (robust) problem: a slip of k cycles
// in arc A from epoch e on leaves A's carrier residuals k cycles off from e on (and not before),
// while the robust loss keeps the states on the other satellites.
//
// Per arc, per epoch it is observed, the residual series s(t) = mean over the carrier factors
// of that epoch that touch the arc, in cycles, signed so that a jump of the arc's phase by +k
// moves s by +k: -r/lambda where the arc is the satellite's, +r/lambda where it is the
// reference's (r = predicted - observed). At each epoch e of the arc, the step
//   jump = median(s[e .. e+W-1]) - median(s[e-W .. e-1])
// (medians: a single outlier is not a step) is tested against
//   sigma_jump = 1.2533 sigma_s sqrt(1/n_before + 1/n_after)     (1.2533: a median's efficiency)
// with sigma_s the arc's own scatter (MAD of its first differences / sqrt 2, robust to the steps
// themselves), or the model's (the factors' sigmas) on arcs of 10 epochs or fewer. The scatter,
// not the model: the configured carrier sigma is a conservative bound (sim_drive_a: 1.8 times
// the simulator's noise; geonet: 8 times the residuals' scatter), and a slip the geometry has
// mostly absorbed leaves a step far below the model's sigma but far above the data's. A step is
// a candidate when |jump| / sigma_jump exceeds the two-sided normal quantile of the false-alarm
// probability, |jump| >= minCycles (the smallest slip a receiver makes is half a cycle, and
// where few satellites see an epoch the states absorb most of it: geonet's 1-cycle slip on both
// bands of G19 leaves a 0.18-cycle step on L2 and none on L1), and it
// persists: at least minAfter epochs from e on. Of a run of epochs that pass (the windows overlap
// the slip), the one with the largest first difference |s(e) - s(e-1)| is the slip epoch.
#include "slipguard/graph/session_problem.h"
#include "slipguard/graph/slip_candidate.h"

#include <vector>

namespace slipguard::graph {

struct ResidualStepOptions {
  int window = 5;             // epochs each side
  int minAfter = 2;           // epochs the step must persist
  double falseAlarm = 1e-6;   // per tested epoch
  double minCycles = 0.15;
};

/// The residual series of one arc (cycles) at the epochs it is observed, with the model sigma.
struct ArcResidualSeries {
  std::vector<int> epochs;
  std::vector<double> cycles, sigma;
};
std::vector<ArcResidualSeries> arcResidualSeries(const SessionProblem& problem);

/// The step candidates of one series (arc id `arc`), as above.
std::vector<SlipCandidate> residualSteps(const ArcResidualSeries& series, int arc, const ResidualStepOptions& options);

/// Every arc's step candidates, strongest first.
std::vector<SlipCandidate> screenResidualSteps(const SessionProblem& problem, const ResidualStepOptions& options);

}  // namespace slipguard::graph
