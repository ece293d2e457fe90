#include "slipguard/graph/cost_attribution.h"

#include "slipguard/core/statistics.h"

#include <algorithm>
#include <set>
#include <utility>

namespace slipguard::graph {

CarrierCosts::CarrierCosts(SessionProblem& problem) {
  for (const auto& f : problem.factors()) {
    if (f.kind != FactorKind::Carrier) continue;
    double cost = 0;
    problem.problem().EvaluateResidualBlock(f.block, true, &cost, nullptr, nullptr);
    byEpoch_[f.epoch][{f.sat, f.ref, f.signal}] = cost;
  }
}

namespace {

// A culprit's own factors rose by more than one sigma's worth on average (cost u^2/2 at u = 1):
// a wrong cycle moves each factor of its arc by tens of sigmas, a correct merge's neighbours
// (the states it moves) by a small fraction of one.
constexpr double kMinMeanRise = 0.5;
using FactorId = std::pair<int, CarrierCosts::Key>;

// Each factor of the footprint present in both problems, with its rise.
std::vector<std::pair<FactorId, double>> footprintRises(const CarrierCosts& before, const CarrierCosts& after,
                                                        const CostFootprint& footprint) {
  std::vector<std::pair<FactorId, double>> out;
  const auto& a = after.byEpoch();
  const auto& b = before.byEpoch();
  for (auto epoch = a.lower_bound(footprint.firstEpoch); epoch != a.end() && epoch->first <= footprint.lastEpoch; ++epoch) {
    const auto was = b.find(epoch->first);
    if (was == b.end()) continue;
    for (const auto& [key, cost] : epoch->second) {
      const auto& [sat, ref, signal] = key;
      if (signal != footprint.signal || (sat != footprint.sat && ref != footprint.sat)) continue;
      const auto old = was->second.find(key);
      if (old != was->second.end()) out.push_back({{epoch->first, key}, cost - old->second});
    }
  }
  return out;
}

// The mean rise per factor not yet blamed, over the whole footprint or, where it splits, over
// the side that rose more per factor (whichever is largest).
double largestMeanRise(const std::vector<std::pair<FactorId, double>>& rises, int split, const std::set<FactorId>& blamed) {
  double sum[3] = {0, 0, 0};
  int count[3] = {0, 0, 0};
  for (const auto& [id, r] : rises) {
    if (blamed.count(id)) continue;
    const int side = split < 0 ? 0 : id.first < split ? 1 : 2;
    sum[0] += r, ++count[0];
    if (side > 0) sum[side] += r, ++count[side];
  }
  double best = 0;
  for (int k = 0; k < 3; ++k)
    if (count[k] > 0) best = std::max(best, sum[k] / count[k]);
  return best;
}

}  // namespace

double attributedRise(const CarrierCosts& before, const CarrierCosts& after, const std::vector<CostFootprint>& footprints) {
  std::map<FactorId, double> rises;
  for (const auto& fp : footprints)
    for (const auto& [id, r] : footprintRises(before, after, fp)) rises[id] = r;
  double rise = 0;
  for (const auto& [id, r] : rises) rise += r;
  return rise;
}

std::vector<std::size_t> findCulprits(const CarrierCosts& before, const CarrierCosts& after,
                                      const std::vector<CostFootprint>& footprints, const std::vector<double>& allowed) {
  std::vector<std::vector<std::pair<FactorId, double>>> rises;
  std::vector<double> excess, concentration;
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < footprints.size(); ++i) {
    rises.push_back(footprintRises(before, after, footprints[i]));
    double sum = 0;
    for (const auto& [id, r] : rises.back()) sum += r;
    excess.push_back(sum - allowed[i]);
    concentration.push_back(largestMeanRise(rises.back(), footprints[i].splitEpoch, {}));
    if (excess.back() > 0) order.push_back(i);
  }
  // Most concentrated first: a wrong integer raises each factor of its own arc by tens of
  // sigmas; a reference satellite's footprint holds those factors too, among many that did not rise.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return concentration[a] > concentration[b]; });
  std::set<FactorId> blamed;
  std::vector<std::size_t> culprits;
  for (const std::size_t i : order) {
    double own = 0;
    for (const auto& [id, r] : rises[i])
      if (!blamed.count(id)) own += r;
    if (own <= allowed[i] || largestMeanRise(rises[i], footprints[i].splitEpoch, blamed) < kMinMeanRise) continue;
    culprits.push_back(i);
    for (const auto& [id, r] : rises[i]) blamed.insert(id);
  }
  return culprits;
}

std::vector<std::size_t> decisionsFailingCostCheck(const CarrierCosts& before, const CarrierCosts& after,
                                                   const std::vector<CheckedDecision>& decisions, double falseAlarm,
                                                   int* failingBlocks) {
  std::map<int, std::vector<std::size_t>> byBlock;
  for (std::size_t i = 0; i < decisions.size(); ++i) byBlock[decisions[i].block].push_back(i);
  std::vector<std::size_t> undo;
  for (const auto& [block, members] : byBlock) {
    std::vector<CostFootprint> footprints;
    std::vector<double> allowed;
    double fit = 0;
    for (const std::size_t i : members) {
      footprints.push_back(decisions[i].footprint);
      allowed.push_back(allowedCostRise(decisions[i].fit, 1, falseAlarm));
      fit += decisions[i].fit;
    }
    if (attributedRise(before, after, footprints) <= allowedCostRise(fit, static_cast<int>(members.size()), falseAlarm)) continue;
    if (failingBlocks) ++*failingBlocks;
    for (const std::size_t c : findCulprits(before, after, footprints, allowed)) undo.push_back(members[c]);
  }
  return undo;
}

double totalCost(SessionProblem& problem) {
  double cost = 0;
  problem.problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost;
}

double allowedCostRise(double fit, int dof, double falseAlarm) {
  return 0.5 * (fit + chiSquareUpperQuantile(std::max(dof, 1), falseAlarm));
}

}  // namespace slipguard::graph
