#include "slipguard/graph/slip_stage.h"

#include "slipguard/core/statistics.h"
#include "slipguard/graph/carrier_edits.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

namespace slipguard::graph {
namespace {

struct CandidateInfo {
  std::string detector;
  double statistic = 0, threshold = 0;
};
using CarrierKey = std::tuple<gnss::SatId, std::string, int>;  // satellite, rover code, epoch

double totalCost(SessionProblem& problem) {
  double cost = 0;
  problem.problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost;
}

// This round's candidates: strongest first; one on the same arc as a stronger one nearby, or
// sharing a carrier factor with it at its epoch, waits (a reference's slip shows on every DD).
std::vector<SlipCandidate> takeCandidates(const SessionProblem& problem, std::vector<SlipCandidate> candidates) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const SlipCandidate& a, const SlipCandidate& b) { return a.statistic > b.statistic; });
  std::set<std::tuple<int, int, int>> paired;  // epoch, lower arc, higher arc
  for (const auto& f : problem.factors())
    if (f.kind == FactorKind::Carrier) paired.insert({f.epoch, std::min(f.arc, f.refArc), std::max(f.arc, f.refArc)});
  std::vector<SlipCandidate> taken;
  for (const auto& c : candidates) {
    if (c.epoch <= problem.arcs()[c.arc].firstEpoch) continue;  // the arc already starts there
    const bool blocked = std::any_of(taken.begin(), taken.end(), [&](const SlipCandidate& t) {
      if (std::abs(t.epoch - c.epoch) > 1) return false;
      if (t.arc == c.arc) return true;
      const int lo = std::min(t.arc, c.arc), hi = std::max(t.arc, c.arc);
      return paired.count({c.epoch, lo, hi}) > 0 || paired.count({t.epoch, lo, hi}) > 0;
    });
    if (!blocked) taken.push_back(c);
  }
  return taken;
}

// A float jump k + 1/2 within z sigma that no integer explains.
bool isHalfCycle(const ArcJump& j, double z) {
  const double fraction = std::abs(j.floatCycles - std::round(j.floatCycles));
  return fraction > z * j.sigma && std::abs(fraction - 0.5) < z * j.sigma;
}

// A receiver-wide event: where more than half of a system and signal's arcs tracked at an epoch
// break there, the others break too. Their slips cannot show in residuals any more (nothing
// continuous is left to hold the states), and one unflagged slip among them would corrupt the
// float solution of the whole session (nagoya with every carrier slipping at one epoch: five
// BeiDou carriers without a second band slipped unseen and nothing was fixed). Returns how many.
int breakReceiverWide(Session& session, const SessionProblem& problem, std::map<CarrierKey, CandidateInfo>& candidates) {
  std::map<std::pair<std::string, int>, int> breaking;  // (group, epoch) -> arcs starting there after another
  for (const auto& arc : problem.arcs())
    if (arc.previous >= 0) ++breaking[{arc.group(), arc.firstEpoch}];
  int added = 0;
  for (const auto& [key, count] : breaking) {
    const auto& [group, epoch] = key;
    std::vector<const AmbiguityArc*> through;  // arcs of the group going on across the epoch
    for (const auto& arc : problem.arcs())
      if (arc.group() == group && arc.firstEpoch < epoch && arc.lastEpoch >= epoch) through.push_back(&arc);
    if (through.empty() || count <= static_cast<int>(through.size())) continue;
    for (const AmbiguityArc* arc : through)
      if (setArcLink(session, arc->sat, arc->code, epoch, ArcLink::Break)) {
        candidates[{arc->sat, arc->code, epoch}] = {"receiver_wide", static_cast<double>(count),
                                                    0.5 * (count + static_cast<double>(through.size()))};
        ++added;
      }
  }
  return added;
}

struct ArcBreak {
  int before = -1, after = -1;
  CandidateInfo why;
  bool tried = false;  // its jump went to validation
};

// Every break between consecutive arcs of one satellite and signal, with what caused it.
std::vector<ArcBreak> arcBreaks(const SessionProblem& problem,
                                const std::map<CarrierKey, CandidateInfo>& candidates, double maxGap,
                                double maxRepairGap) {
  std::vector<ArcBreak> out;
  const auto& states = problem.states();
  for (const auto& arc : problem.arcs()) {
    if (arc.previous < 0) continue;
    const AmbiguityArc& before = problem.arcs()[arc.previous];
    ArcBreak b{before.id, arc.id, {}, false};
    const double gap = states[static_cast<std::size_t>(arc.firstEpoch)].time - states[static_cast<std::size_t>(before.lastEpoch)].time;
    switch (arc.start) {
      case ArcStart::Split: {
        const auto it = candidates.find({arc.sat, arc.code, arc.firstEpoch});
        b.why = it != candidates.end() ? it->second : CandidateInfo{"split", 0, 0};
        break;
      }
      case ArcStart::LossOfLock: b.why = {"lli", 1, 1}; break;
      case ArcStart::PreScreen: b.why = {arc.preScreen->detector, arc.preScreen->statistic, arc.preScreen->threshold}; break;
      default: b.why = {"gap", gap, maxGap}; break;
    }
    // GLONASS FDMA: the jump between two arcs is no integer to repair; the new arc stays float.
    b.tried = gap <= maxRepairGap && !arc.fdma();
    out.push_back(b);
  }
  return out;
}

}  // namespace

SlipStageResult runSlipStage(Session& session, std::unique_ptr<SessionProblem>& problem,
                             const SessionProblemOptions& problemOptions, const SlipStageOptions& options,
                             const StageSolver& solve) {
  SlipStageResult result;
  if (!options.enabled) return result;
  const auto start = std::chrono::steady_clock::now();
  auto rebuild = [&](const std::string& stage) {
    auto next = std::make_unique<SessionProblem>(session, problemOptions, problem.get());
    next->setRobust(true);
    problem = std::move(next);
    solve(*problem, stage);
    ++result.rebuilds;
  };

  // 1. Detect and break.
  std::map<CarrierKey, CandidateInfo> candidates;
  std::vector<SlipCandidate> pending;
  if (options.imuInnovation && problem->hasImu()) pending = screenImuInnovations(*problem, options.innovation);
  for (int round = 1; round <= options.maxRounds; ++round) {
    std::vector<SlipCandidate> found = screenResidualSteps(*problem, options.steps);
    found.insert(found.end(), pending.begin(), pending.end());
    pending.clear();
    const std::vector<SlipCandidate> taken = takeCandidates(*problem, found);
    if (taken.empty()) break;
    // A slip usually hits every carrier of the satellite, and where the geometry absorbs most of
    // it (few satellites, no IMU) only one band's residual may show it: the satellite's other
    // carriers break there too (a jump of 0 is then rejected at no cost).
    for (const auto& c : taken) {
      const gnss::SatId sat = problem->arcs()[c.arc].sat;
      for (const auto& arc : problem->arcs()) {
        if (arc.sat != sat || arc.firstEpoch >= c.epoch || arc.lastEpoch < c.epoch) continue;
        if (candidates.count({arc.sat, arc.code, c.epoch})) continue;
        if (setArcLink(session, arc.sat, arc.code, c.epoch, ArcLink::Break))
          candidates[{arc.sat, arc.code, c.epoch}] = {c.detector, c.statistic, c.threshold};
      }
    }
    result.rounds = round;
    rebuild("slip_split_" + std::to_string(round));
  }

  if (breakReceiverWide(session, *problem, candidates) > 0) rebuild("slip_split_receiver_wide");

  // 2. Estimate every break's jump; 3. decide jointly.
  std::vector<ArcBreak> breaks = arcBreaks(*problem, candidates, problemOptions.maxGapSeconds, options.maxRepairGapS);
  std::vector<ArcJump> jumps;
  std::vector<std::size_t> jumpOf(breaks.size(), SIZE_MAX);
  for (std::size_t i = 0; i < breaks.size(); ++i)
    if (breaks[i].tried) {
      jumpOf[i] = jumps.size();
      jumps.push_back(ArcJump{breaks[i].before, breaks[i].after, 0, 0, std::nullopt});
    }
  // Jumps further apart than a repairable outage are decided apart.
  const int repairEpochs = static_cast<int>(std::ceil(options.maxRepairGapS / std::max(session.interval, 1e-3))) + 1;
  const auto blocks = jumpBlocks(jumps, problem->arcs(), repairEpochs, options.maxJumpsPerDecision);
  if (const auto covariances = estimateArcJumps(*problem, jumps, blocks))
    result.validation = resolveArcJumpBlocks(jumps, blocks, *covariances, problem->arcs(), session.bands, options.validation,
                                             options.maxJumpSigma, options.costFalseAlarm, options.jumpSigmaFloor);
  else
    result.validation.reason = "the arcs' covariance could not be computed";

  const Session beforeMerge = session;  // to undo the merges if the cost check fails
  const double splitCost = totalCost(*problem);
  std::map<int, long long> offset;  // per arc: cycles its carriers were shifted by (chained merges)
  const double halfCycleZ = twoSidedNormalQuantile(options.halfCycleFalseAlarm);
  int merges = 0;
  const auto& states = problem->states();
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    const ArcBreak& b = breaks[i];
    const AmbiguityArc& after = problem->arcs()[b.after];
    SlipDecisionRecord d;
    d.time = states[static_cast<std::size_t>(after.firstEpoch)].time;
    d.sat = after.sat;
    d.signal = after.code;
    d.detector = b.why.detector;
    d.statistic = b.why.statistic;
    d.threshold = b.why.threshold;
    d.status = "new_arc";
    if (jumpOf[i] != SIZE_MAX) {
      const ArcJump& j = jumps[jumpOf[i]];
      d.floatJumpCycles = j.floatCycles;
      d.jumpSigmaCycles = j.sigma;
      if (j.commonShift) d.note = "common_shift";
      if (j.integer) {
        const long long total = offset[b.before] + *j.integer;
        offset[b.after] = total;
        setArcLink(session, after.sat, after.code, after.firstEpoch, ArcLink::Continue);
        if (total != 0) shiftCarrier(session, after.sat, after.code, after.firstEpoch, after.lastEpoch, -static_cast<double>(total));
        d.status = *j.integer == 0 ? "rejected" : "repaired";
        if (*j.integer != 0) d.repairedCycles = *j.integer;
        ++merges;
      } else if (isHalfCycle(j, halfCycleZ)) {
        d.note = "half_cycle";
        for (auto& c : session.epochs[static_cast<std::size_t>(after.firstEpoch)].carriers)
          if (c.sat == after.sat && c.code == after.code) c.floatOnly = true;
        problem->arcs()[b.after].floatOnly = true;  // (and in every rebuild, from the session)
      }
    }
    result.decisions.push_back(d);
  }

  // 4. Merge, solve, check the cost.
  if (merges > 0) {
    rebuild("slip_merged");
    const double rise = totalCost(*problem) - splitCost;
    // Linearised, the merges raise the cost by F/2 (F the jumps' fit to their integers, itself
    // about chi-square of `merges` dof); a wrong integer raises it by hundreds (a cycle is tens
    // of sigmas on every epoch of the arc).
    const double allowed = 0.5 * (result.validation.fitOfValidated + chiSquareUpperQuantile(merges, options.costFalseAlarm));
    if (rise > allowed) {
      result.costCheckPassed = false;
      session = beforeMerge;
      for (auto& d : result.decisions)
        if (d.status != "new_arc") d.status = "new_arc", d.repairedCycles.reset();
      rebuild("slip_unmerged");
    }
  }
  for (const auto& d : result.decisions)
    (d.status == "repaired" ? result.repaired : d.status == "rejected" ? result.rejected : result.newArcs)++;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace slipguard::graph
