#pragma once
// Where a cost rise comes from. Integer decisions (a slip repaired by merging two arcs, a DD held
// at an integer) are checked by the rise of the robust cost they cause: linearised, correct
// integers raise it by half their fit to the float solution, F/2 with F = (a - z)^T Q^-1 (a - z),
// about chi-square; a wrong cycle raises it by tens of sigmas on every epoch of the arc. When the
// rise of a whole set is too large, the culprits are found by attributing the rise to the carrier
// factors each decision touches: a decision's footprint is the DD carrier factors of its
// satellite and signal (as the satellite or the reference of the DD) over its epochs. Factors are
// matched between two problems of one session by what they observe (epoch, satellites, signal),
// not by arc, since merging or splitting renumbers the arcs.
#include "slipguard/graph/session_problem.h"

#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace slipguard::graph {

/// Robust cost of every DD carrier factor of a solved problem, by epoch and (sat, ref, signal).
class CarrierCosts {
 public:
  using Key = std::tuple<gnss::SatId, gnss::SatId, std::string>;  // sat, ref, signal
  using EpochCosts = std::map<Key, double>;
  explicit CarrierCosts(SessionProblem& problem);
  explicit CarrierCosts(std::map<int, EpochCosts> byEpoch) : byEpoch_(std::move(byEpoch)) {}
  const std::map<int, EpochCosts>& byEpoch() const { return byEpoch_; }

 private:
  std::map<int, EpochCosts> byEpoch_;
};

/// The carrier factors one decision touches: satellite and rover signal, epochs inclusive. A
/// merge of two arcs splits at the later arc's first epoch (`splitEpoch`, -1: no split): a wrong
/// integer leaves the shared ambiguity fitted to the longer side and its rise on the shorter one,
/// so the per-factor test looks at each side too.
struct CostFootprint {
  gnss::SatId sat;
  std::string signal;
  int firstEpoch = 0, lastEpoch = -1;
  int splitEpoch = -1;
};

/// The decisions to undo: those whose footprint's rise exceeds `allowed` (per decision) and
/// averages at least one sigma's worth per factor (0.5), taken greedily, the most concentrated
/// rise (per factor) first; a factor blamed on a decision already taken counts for no other (a
/// wrong integer of a satellite also raises its DDs in the footprint of their reference
/// satellite, spread over many factors that did not rise, and moves the shared states a little).
/// Returns indices into `footprints`.
std::vector<std::size_t> findCulprits(const CarrierCosts& before, const CarrierCosts& after,
                                      const std::vector<CostFootprint>& footprints, const std::vector<double>& allowed);

/// The rise over the union of several footprints (a factor in two of them counted once).
double attributedRise(const CarrierCosts& before, const CarrierCosts& after, const std::vector<CostFootprint>& footprints);

/// One integer decision for the block check: its footprint, its share of its block's fit to
/// the integers, and its decision block (decisions of one block were taken jointly).
struct CheckedDecision {
  CostFootprint footprint;
  double fit = 0;
  int block = 0;
};

/// The cost check of a set of integer decisions, per decision block: a block whose footprints'
/// rise (before -> after) exceeds allowedCostRise(its fit, its count, falseAlarm) fails, and its
/// culprits (findCulprits, each allowed allowedCostRise(fit, 1, falseAlarm)) are to be undone. A
/// failing block without a culprit keeps its decisions: its excess is spread thin over its
/// factors (the robust loss, multipath correlated in time), which no wrong integer does.
/// Returns the indices into `decisions` to undo; `failingBlocks` (optional) counts the failures.
std::vector<std::size_t> decisionsFailingCostCheck(const CarrierCosts& before, const CarrierCosts& after,
                                                   const std::vector<CheckedDecision>& decisions, double falseAlarm,
                                                   int* failingBlocks = nullptr);

/// Total cost (with the robust losses as they are set) of the problem at its current values.
double totalCost(SessionProblem& problem);

/// The largest cost rise consistent with correct integers: F/2 plus half the chi-square
/// quantile of `dof` at `falseAlarm` (the fit's own spread), with at least one dof.
double allowedCostRise(double fit, int dof, double falseAlarm);

}  // namespace slipguard::graph
