#include "slipguard/graph/slip_stage.h"

#include "slipguard/core/statistics.h"
#include "slipguard/graph/burst_stretches.h"
#include "slipguard/graph/carrier_edits.h"
#include "slipguard/graph/cost_attribution.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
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
  CostFootprint footprint;  // the merged arc's carrier factors: both arcs' epochs, split at the later's first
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
    ArcBreak b;
    b.before = before.id;
    b.after = arc.id;
    b.footprint = CostFootprint{arc.sat, arc.code, before.firstEpoch, arc.lastEpoch, arc.firstEpoch};
    const double gap = states[static_cast<std::size_t>(arc.firstEpoch)].time - states[static_cast<std::size_t>(before.lastEpoch)].time;
    switch (arc.start) {
      case ArcStart::Split: {
        const auto it = candidates.find({arc.sat, arc.code, arc.firstEpoch});
        b.why = it != candidates.end() ? it->second : CandidateInfo{"split", 0, 0};
        break;
      }
      case ArcStart::LossOfLock: b.why = {"lli", 1, 1}; break;
      case ArcStart::HalfCycle: b.why = {"half_cycle_flag", 1, 1}; break;
      case ArcStart::PreScreen: b.why = {arc.preScreen->detector, arc.preScreen->statistic, arc.preScreen->threshold}; break;
      default: b.why = {"gap", gap, maxGap}; break;
    }
    // GLONASS FDMA, and a half-cycle flag's change (either side float-only or the receiver
    // shifting the phase by half a cycle): the jump between two arcs is no integer to repair.
    b.tried = gap <= maxRepairGap && !arc.fdma() && arc.start != ArcStart::HalfCycle && !before.floatOnly && !arc.floatOnly;
    out.push_back(b);
  }
  return out;
}


// Applies `merge` (per break: its integer, or nullopt where the break stays) to `session`, a copy
// of the session with every break: the later arc continues the earlier one, its carriers shifted
// by the integers chained along the satellite's arcs. Returns the number of merges.
int applyMerges(Session& session, const std::vector<ArcBreak>& breaks, const std::vector<std::optional<long long>>& merge) {
  std::map<int, long long> offset;  // per arc: cycles its carriers are shifted by
  int merges = 0;
  for (std::size_t i = 0; i < breaks.size(); ++i) {
    if (!merge[i]) continue;
    const ArcBreak& b = breaks[i];
    const long long total = offset[b.before] + *merge[i];
    offset[b.after] = total;
    // The later arc: from the footprint's split to its end.
    const CostFootprint& f = b.footprint;
    setArcLink(session, f.sat, f.signal, f.splitEpoch, ArcLink::Continue);
    if (total != 0) shiftCarrier(session, f.sat, f.signal, f.splitEpoch, f.lastEpoch, -static_cast<double>(total));
    ++merges;
  }
  return merges;
}

// A break as the first decision round saw it, before a burst stretch replaced it.
struct FirstLook {
  CandidateInfo why;
  double floatJump = std::numeric_limits<double>::quiet_NaN();  // cycles, where it was tried
};

// slips.csv for the burst stretches (burst_stretches.h): the jump across a stretch is the
// decision of the break into the arc after it. It is written at the break that took it: where
// it is a repair by k, the break whose own float jump (first round) was nearest k; a new arc,
// the one whose own jump was largest (a slip's, where one is inside); rejected (nothing jumped),
// the stretch's loss of lock if it has one, else its first break (a burst's onset). The other
// breaks are written as rejected (no jump taken there: the carriers between were dropped), all
// with note `burst`.
void recordBurstStretches(const std::vector<BurstStretch>& stretches, const std::map<CarrierKey, FirstLook>& firstLook,
                          const SessionProblem& problem, SlipStageResult& result) {
  if (stretches.empty()) return;
  const auto& states = problem.states();
  auto time = [&](int epoch) { return states[static_cast<std::size_t>(epoch)].time; };
  for (const auto& s : stretches) {
    ++result.burstStretches;
    result.burstCarriersDropped += static_cast<std::size_t>(s.lastEpoch - s.firstEpoch + 1);
    auto look = [&](int epoch) {
      const auto it = firstLook.find({s.sat, s.code, epoch});
      return it == firstLook.end() ? FirstLook{} : it->second;
    };
    const GpsTime after = time(s.afterEpoch);
    const auto d = std::find_if(result.decisions.begin(), result.decisions.end(), [&](const SlipDecisionRecord& r) {
      return r.sat == s.sat && r.signal == s.code && std::abs(r.time - after) < 1e-6;
    });
    int at = s.breakEpochs.front();
    if (d != result.decisions.end() && (d->repairedCycles || d->status == "new_arc")) {
      // A repair by k: the break whose own jump was nearest k; a new arc: the largest own jump.
      double best = std::numeric_limits<double>::infinity();
      for (const int e : s.breakEpochs) {
        const double j = look(e).floatJump;
        const double score = d->repairedCycles ? std::abs(j - static_cast<double>(*d->repairedCycles)) : -std::abs(j);
        if (score < best) best = score, at = e;
      }
    } else {
      for (const int e : s.breakEpochs)
        if (look(e).why.detector == "lli") {
          at = e;
          break;
        }
    }
    auto describe = [&](SlipDecisionRecord& r, int epoch) {
      const FirstLook l = look(epoch);
      r.time = time(epoch);
      if (!l.why.detector.empty()) r.detector = l.why.detector, r.statistic = l.why.statistic, r.threshold = l.why.threshold;
    };
    if (d != result.decisions.end()) {
      describe(*d, at);
      if (d->note.empty()) d->note = "burst";
    }
    for (const int e : s.breakEpochs) {
      if (e == at) continue;
      SlipDecisionRecord r;
      r.sat = s.sat;
      r.signal = s.code;
      describe(r, e);
      r.status = "rejected";
      r.note = "burst";
      result.decisions.push_back(r);
    }
  }
  std::stable_sort(result.decisions.begin(), result.decisions.end(),
                   [](const SlipDecisionRecord& a, const SlipDecisionRecord& b) { return a.time - b.time < 0; });
}

struct EstimatedBreaks {
  std::vector<ArcBreak> breaks;
  std::vector<ArcJump> jumps;      // of the breaks tried
  std::vector<std::size_t> jumpOf;  // per break: its jump, SIZE_MAX where not tried
  std::vector<std::vector<std::size_t>> blocks;  // jumps decided jointly
  ArcJumpValidation validation;
};

// Steps 2 and 3 up to the decisions: every break's float jump and the joint validation, per
// block of jumps near in time.
EstimatedBreaks estimateBreaks(SessionProblem& problem, const std::map<CarrierKey, CandidateInfo>& candidates,
                               const Session& session, const SessionProblemOptions& problemOptions,
                               const SlipStageOptions& options) {
  EstimatedBreaks e;
  e.breaks = arcBreaks(problem, candidates, problemOptions.maxGapSeconds, options.maxRepairGapS);
  e.jumpOf.assign(e.breaks.size(), SIZE_MAX);
  for (std::size_t i = 0; i < e.breaks.size(); ++i)
    if (e.breaks[i].tried) {
      e.jumpOf[i] = e.jumps.size();
      e.jumps.push_back(ArcJump{e.breaks[i].before, e.breaks[i].after, 0, 0, std::nullopt});
    }
  // Jumps further apart than a repairable outage are decided apart.
  const int repairEpochs = static_cast<int>(std::ceil(options.maxRepairGapS / std::max(session.interval, 1e-3))) + 1;
  e.blocks = jumpBlocks(e.jumps, problem.arcs(), repairEpochs, options.maxJumpsPerDecision);
  if (const auto covariances = estimateArcJumps(problem, e.jumps, e.blocks))
    e.validation = resolveArcJumpBlocks(e.jumps, e.blocks, *covariances, problem.arcs(), session.bands, options.validation,
                                        options.maxJumpSigma, options.costFalseAlarm, options.jumpSigmaFloor);
  else
    e.validation.reason = "the arcs' covariance could not be computed";
  return e;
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

  // 2. Estimate every break's jump; 3. decide jointly. Where a run of short pieces of one
  // carrier did not validate (a multipath burst, burst_stretches.h), its carriers are dropped
  // and every break decided again, the run's as one jump across it.
  EstimatedBreaks estimated = estimateBreaks(*problem, candidates, session, problemOptions, options);
  std::vector<BurstStretch> stretches;
  std::map<CarrierKey, FirstLook> firstLook;  // each break before the drop, by the arc it starts
  if (options.burstStretches) {
    std::set<int> undecidedAfter;  // arcs after a break whose jump was tried and did not validate
    const double z = twoSidedNormalQuantile(options.halfCycleFalseAlarm);
    for (std::size_t i = 0; i < estimated.breaks.size(); ++i) {
      const std::size_t j = estimated.jumpOf[i];
      if (j != SIZE_MAX && !estimated.jumps[j].integer && !isHalfCycle(estimated.jumps[j], z))
        undecidedAfter.insert(estimated.breaks[i].after);
    }
    const auto undecided = [&](int arc) { return undecidedAfter.count(arc) > 0; };
    for (const auto& stretch : findBurstStretches(*problem, options.bursts, problemOptions.maxGapSeconds, undecided))
      if (dropCarrier(session, stretch.sat, stretch.code, stretch.firstEpoch, stretch.lastEpoch)) stretches.push_back(stretch);
    if (!stretches.empty()) {
      for (std::size_t i = 0; i < estimated.breaks.size(); ++i) {
        const ArcBreak& b = estimated.breaks[i];
        const AmbiguityArc& after = problem->arcs()[b.after];
        FirstLook& l = firstLook[{after.sat, after.code, after.firstEpoch}];
        l.why = b.why;
        if (estimated.jumpOf[i] != SIZE_MAX) l.floatJump = estimated.jumps[estimated.jumpOf[i]].floatCycles;
      }
      rebuild("slip_burst_dropped");
      estimated = estimateBreaks(*problem, candidates, session, problemOptions, options);
    }
  }
  const std::vector<ArcBreak>& breaks = estimated.breaks;
  std::vector<ArcJump>& jumps = estimated.jumps;
  const std::vector<std::size_t>& jumpOf = estimated.jumpOf;
  const auto& blocks = estimated.blocks;
  result.validation = estimated.validation;

  // 3. Record each break's decision; a validated jump merges its two arcs at its integer.
  if (options.afterValidation) options.afterValidation(jumps);
  std::vector<std::optional<long long>> merge(breaks.size());
  std::vector<std::size_t> blockOfJump(jumps.size(), SIZE_MAX), blockOf(breaks.size(), SIZE_MAX);
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (const std::size_t j : blocks[b]) blockOfJump[j] = b;
  for (std::size_t i = 0; i < breaks.size(); ++i)
    if (jumpOf[i] != SIZE_MAX) blockOf[i] = blockOfJump[jumpOf[i]];
  const double halfCycleZ = twoSidedNormalQuantile(options.halfCycleFalseAlarm);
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
        merge[i] = *j.integer;
        d.status = *j.integer == 0 ? "rejected" : "repaired";
        if (*j.integer != 0) d.repairedCycles = *j.integer;
      } else if (isHalfCycle(j, halfCycleZ)) {
        d.note = "half_cycle";
        for (auto& c : session.epochs[static_cast<std::size_t>(after.firstEpoch)].carriers)
          if (c.sat == after.sat && c.code == after.code) c.floatOnly = true;
        problem->arcs()[b.after].floatOnly = true;  // (and in every rebuild, from the session)
      }
    }
    result.decisions.push_back(d);
  }

  // 4. Merge, solve, check the cost rise per decision block (one tunnel's or one slip epoch's
  // jumps, jumpBlocks): linearised, a block of correct integers raises it by half its fit plus
  // chi-square spread; where a block rises more, the merges whose own carrier factors carry the
  // excess are undone (cost_attribution.h) and the rest merged again and checked. The other
  // blocks keep their repairs.
  const Session split = session;
  const CarrierCosts splitCosts(*problem);
  const double splitCost = totalCost(*problem);
  for (int round = 0;; ++round) {
    session = split;
    const int merges = applyMerges(session, breaks, merge);
    if (merges == 0) {
      if (round > 0) rebuild("slip_unmerged");
      break;
    }
    rebuild(round == 0 ? "slip_merged" : "slip_merged_" + std::to_string(round + 1));
    const CarrierCosts mergedCosts(*problem);
    double fitAll = 0;
    for (std::size_t i = 0; i < breaks.size(); ++i)
      if (merge[i]) fitAll += jumps[jumpOf[i]].fit;
    result.costRise = totalCost(*problem) - splitCost;
    result.allowedCostRise = allowedCostRise(fitAll, merges, options.costFalseAlarm);
    std::vector<CheckedDecision> checked;
    std::vector<std::size_t> breakOf;
    for (std::size_t i = 0; i < breaks.size(); ++i)
      if (merge[i]) {
        checked.push_back({breaks[i].footprint, jumps[jumpOf[i]].fit, static_cast<int>(blockOf[i])});
        breakOf.push_back(i);
      }
    const int failedBefore = result.blocksFailingCostCheck;
    const std::vector<std::size_t> undo = decisionsFailingCostCheck(
        splitCosts, mergedCosts, checked, options.costFalseAlarm, &result.blocksFailingCostCheck);
    for (const std::size_t c : undo) {
      const std::size_t i = breakOf[c];
      merge[i].reset();
      result.decisions[i].status = "new_arc";
      result.decisions[i].repairedCycles.reset();
      result.decisions[i].note = "cost_check";
      ++result.mergesUndone;
    }
    if (result.blocksFailingCostCheck > failedBefore && round == 0) result.costCheckPassed = false;
    if (undo.empty()) break;
    if (round + 1 >= options.maxCostCheckRounds) {  // the last undo is solved, not checked again
      session = split;
      rebuild(applyMerges(session, breaks, merge) > 0 ? "slip_merged_final" : "slip_unmerged");
      break;
    }
  }
  recordBurstStretches(stretches, firstLook, *problem, result);
  for (const auto& d : result.decisions)
    (d.status == "repaired" ? result.repaired : d.status == "rejected" ? result.rejected : result.newArcs)++;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace slipguard::graph
