#pragma once
// The slip stage of the batch smoother, between the robust float solve and integer fixing.
//   1. Detect: carrier residual steps of the solved problem (residual_step_screen.h) and, in IMU
//      sessions, the IMU-predicted innovation test (imu_innovation_screen.h). Candidates are taken strongest
//      first; one that shares a carrier factor at its epoch with a stronger one waits for the next
//      round (a slip of a reference satellite shows on every DD against it). Each taken
//      candidate breaks its arc at its epoch (ArcLink::Break), the problem is rebuilt (warm) and
//      solved again; up to maxRounds rounds, until no candidate is left. Where more than half of
//      a system and signal's arcs break at one epoch, the rest break too (detector
//      receiver_wide: with nothing continuous left, their own slips cannot show).
//   2. Estimate: every break between two arcs of one satellite and signal -- the candidates of
//      step 1, the receiver's loss-of-lock flags, the pre-screens' flags and re-acquisitions after
//      an outage of at most maxRepairGapS -- gets its float jump and sigma (arc_jumps.h).
//   3. Decide, jointly (LAMBDA, ratio test and success rate): a jump that validates at a non-zero
//      integer k is `repaired` (the later arc's carriers shifted by -k and the arcs merged), at 0
//      `rejected` (nothing jumped: the arcs merged as they are); one that does not validate stays
//      a `new_arc`, float, and is fixed on its own later -- unless its float jump is a half cycle
//      (k + 1/2 within z sigma and not an integer, z of halfCycleFalseAlarm): a receiver's
//      half-cycle slip leaves the new arc's ambiguity off the integers, so it stays float.
//      A run of arcs of one carrier shorter than a few seconds each, between two longer ones
//      (a multipath burst's flags: burst_stretches.h), whose jumps did not all validate: the
//      run's carriers are dropped and every break decided again, the run's as one jump across.
//   4. Check, per decision block (the jumps decided jointly): the merged problem is solved
//      again and the rise of the robust cost on the carrier factors of each block's merged arcs
//      is compared with the linear prediction (half the jumps' fit to their integers, arc_jumps.h)
//      plus half the chi-square quantile of one degree of freedom per merge at costFalseAlarm.
//      In a block that rises more, the merges whose own factors carry the excess are undone
//      (cost_attribution.h: greedy, most concentrated first), the rest merged, solved and
//      checked again, up to maxCostCheckRounds checks (the last undo is solved, not checked).
//      A failing block without such a merge keeps its repairs (its excess is spread thin, which
//      a wrong integer's is not: it raises the cost on its own arc by tens of sigmas per epoch).
// Each decision is one row of slips.csv (DESIGN.md).
#include "slipguard/core/warnings.h"
#include "slipguard/graph/arc_jumps.h"
#include "slipguard/graph/burst_stretches.h"
#include "slipguard/graph/imu_innovation_screen.h"
#include "slipguard/graph/residual_step_screen.h"
#include "slipguard/graph/session_problem.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace slipguard::graph {

struct SlipDecisionRecord {
  GpsTime time;
  gnss::SatId sat;
  std::string signal;       // rover carrier code
  std::string detector;     // residual_step, imu_innovation, lli, geometry_free, ..., gap
  double statistic = 0, threshold = 0;  // the detector's (lli: 1 and 1; gap: outage s and the gap limit)
  double floatJumpCycles = std::numeric_limits<double>::quiet_NaN(), jumpSigmaCycles = std::numeric_limits<double>::quiet_NaN();
  std::optional<long long> repairedCycles;
  std::string note;          // common_shift: its integer set a tunnel cluster's common shift
                             // (arc_jumps.h); half_cycle: a float jump k + 1/2 (the new arc stays float);
                             // cost_check: validated, but its merge failed the cost check and was undone;
                             // burst: one of a burst stretch's breaks (burst_stretches.h)
  std::string status;       // repaired | new_arc | rejected
};

struct SlipStageOptions {
  bool enabled = true;
  ResidualStepOptions steps;
  int maxRounds = 3;
  double maxRepairGapS = 60.0;  // a re-acquisition after a longer outage is a new arc without a try
  double maxJumpSigma = 0.25;   // cycles: a jump less well determined is not tried
  gnss::AmbiguityResolutionOptions validation{3.0, 0.999, 1};
  double costFalseAlarm = 1e-3;
  double halfCycleFalseAlarm = 1e-3;
  double jumpSigmaFloor = 0.02;  // cycles, in the model test (arc_jumps.h)
  std::size_t maxJumpsPerDecision = 200;  // jumps decided jointly, at most (arc_jumps.h jumpBlocks)
  bool imuInnovation = true;  // IMU sessions: the innovation test's candidates join round 1
  ImuInnovationOptions innovation;
  int maxCostCheckRounds = 4;   // merged solves in step 4, at most
  bool burstStretches = true;   // a run of short pieces that did not validate: decided once across (burst_stretches.h)
  BurstStretchOptions bursts;
  // Test hook: sees (and may change) the validated jumps before they are merged (a test forces
  // a wrong integer to show that the cost check finds it).
  std::function<void(std::vector<ArcJump>&)> afterValidation;
};

struct SlipStageResult {
  std::vector<SlipDecisionRecord> decisions;
  int rounds = 0, rebuilds = 0;
  bool costCheckPassed = true;    // every block passed the first merged solve
  int blocksFailingCostCheck = 0; // block checks that failed, over the rounds
  int mergesUndone = 0;           // validated merges undone by the cost check
  double costRise = 0, allowedCostRise = 0;  // of the last merged solve: its rise and the linear prediction's bound
  ArcJumpValidation validation;
  double seconds = 0;
  std::size_t repaired = 0, newArcs = 0, rejected = 0;
  std::size_t burstStretches = 0, burstCarriersDropped = 0;  // stretches decided across; epochs of carrier dropped
};

/// Runs a solve of the (rebuilt) problem; the batch smoother records it as a stage.
using StageSolver = std::function<void(SessionProblem& problem, const std::string& stage)>;

/// Steps 1-4 on `session` and its solved robust `problem`, which is replaced by the rebuilt,
/// solved one.
SlipStageResult runSlipStage(Session& session, std::unique_ptr<SessionProblem>& problem,
                             const SessionProblemOptions& problemOptions, const SlipStageOptions& options,
                             const StageSolver& solve);

}  // namespace slipguard::graph
