#pragma once
// The batch's check of its fixed set, after the fixed DDs are held and the problem solved again
// (the same rule as the slip stage's merges, cost_attribution.h): per decision block of the
// fixing, the rise of the robust cost over the float solution on the carrier factors of the held
// DDs' arcs is compared with half the block's fit to its integers plus half the chi-square
// quantile of its count. In a block that rises more, the holds whose own factors carry the
// excess are released, the problem is solved again and checked again, up to maxRounds checks
// (the last release is solved, not checked again). A
// wrong DD held at 1e-3 cycles would otherwise be only down-weighted by the carrier's Cauchy
// loss and its epochs still called fixed.
#include "slipguard/graph/ambiguity_fixing.h"
#include "slipguard/graph/cost_attribution.h"

#include <functional>
#include <string>

namespace slipguard::graph {

struct HoldCheckOptions {
  double falseAlarm = 1e-3;
  int maxRounds = 4;
};

struct HoldCheckResult {
  int rounds = 0;            // checks made (solves of the held problem)
  int blocksFailing = 0;     // block checks that failed, over the rounds
  int released = 0;          // holds released
  bool passed = true;        // the first held solve passed every block's check
  double costRise = 0;       // of the final held solve over the float one
};

/// `problem` holds `fixing`'s DDs and has been solved; `floatCosts` are its carrier costs before
/// the holds. Releases failing holds (in the problem and in `fixing`: the DD's `fixed` reset and
/// `released` set, fixedArcs recomputed), calling `solve(stage)` after each release.
HoldCheckResult checkHolds(SessionProblem& problem, AmbiguityFixing& fixing, const CarrierCosts& floatCosts,
                           double floatCost, const HoldCheckOptions& options,
                           const std::function<void(const std::string&)>& solve);

}  // namespace slipguard::graph
