#include "slipguard/graph/hold_check.h"

namespace slipguard::graph {

HoldCheckResult checkHolds(SessionProblem& problem, AmbiguityFixing& fixing, const CarrierCosts& floatCosts,
                           double floatCost, const HoldCheckOptions& options,
                           const std::function<void(const std::string&)>& solve) {
  HoldCheckResult result;
  const AmbiguityArcs& arcs = problem.arcs();
  for (int round = 0; fixing.fixed; ++round) {
    const CarrierCosts heldCosts(problem);
    result.costRise = totalCost(problem) - floatCost;
    ++result.rounds;
    std::vector<CheckedDecision> checked;
    std::vector<std::size_t> ddOf;
    for (std::size_t k = 0; k < fixing.dds.size(); ++k) {
      const DdAmbiguity& dd = fixing.dds[k];
      if (!dd.fixed) continue;
      const AmbiguityArc& arc = arcs[dd.arc];
      checked.push_back({CostFootprint{arc.sat, arc.code, arc.firstEpoch, arc.lastEpoch}, dd.fit, dd.block});
      ddOf.push_back(k);
    }
    const int failedBefore = result.blocksFailing;
    const std::vector<std::size_t> release = decisionsFailingCostCheck(
        floatCosts, heldCosts, checked, options.falseAlarm, &result.blocksFailing);
    if (result.blocksFailing > failedBefore && round == 0) result.passed = false;
    if (release.empty()) break;
    for (const std::size_t c : release) {
      DdAmbiguity& dd = fixing.dds[ddOf[c]];
      problem.releaseDoubleDifference(dd.arc, dd.refArc);
      dd.fixed.reset();
      dd.released = true;
      ++result.released;
    }
    fixing.fixedArcs.clear();
    for (const auto& dd : fixing.dds)
      if (dd.fixed) fixing.fixedArcs.insert(dd.arc), fixing.fixedArcs.insert(dd.refArc);
    fixing.fixed = !fixing.fixedArcs.empty();
    solve("fixed_released_" + std::to_string(round + 1));
    if (round + 1 >= options.maxRounds) break;  // the last release is solved, not checked again
  }
  if (result.released > 0) result.costRise = totalCost(problem) - floatCost;  // of the final solve
  return result;
}

}  // namespace slipguard::graph
