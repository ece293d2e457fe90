// graph::WindowSmoother, its arcs: new arcs and their blocks, the window's own slip test, the
// jump decisions (repairs), and fix-and-hold of the DD ambiguities.
#include "factors/dd_ambiguity_hold_factor.h"
#include "slipguard/core/error.h"
#include "slipguard/core/statistics.h"
#include "slipguard/graph/ambiguity_fixing.h"
#include "slipguard/graph/arc_jumps.h"
#include "window_smoother_parts.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

namespace slipguard::graph {

void WindowSmoother::addArcs(Slot& slot, std::vector<int>& newArcs) {
  for (const auto& c : slot.epoch.carriers) {
    const std::size_t before = arcs_.size();
    const int id = arcs_.observe(c, slot.index, slot.epoch.time);
    slot.arcOf[{c.sat, c.code}] = id;
    if (arcs_.size() > before) newArcs.push_back(id);
    arcSpan_.resize(arcs_.size(), {slot.epoch.time, slot.epoch.time});
    arcSpan_[static_cast<std::size_t>(id)].second = slot.epoch.time;
  }
  for (const int id : newArcs) {
    AmbiguityArc& arc = arcs_[id];
    arc.value = arc.initialValue();
    std::optional<SlipDecisionRecord> slip;
    if (arc.previous >= 0 && activeArcs_.count(arc.previous)) {
      slip.emplace();
      slip->time = slot.epoch.time;
      const AmbiguityArc& before = arcs_[arc.previous];
      const auto last = std::find_if(window_.begin(), window_.end(), [&](const auto& s) { return s->index == before.lastEpoch; });
      const double outage = last == window_.end() ? 0.0 : slot.epoch.time - (*last)->epoch.time;
      switch (arc.start) {
        case ArcStart::LossOfLock: slip->detector = "lli", slip->statistic = slip->threshold = 1; break;
        case ArcStart::PreScreen:
          slip->detector = arc.preScreen->detector;
          slip->statistic = arc.preScreen->statistic;
          slip->threshold = arc.preScreen->threshold;
          break;
        default: slip->detector = "gap", slip->statistic = outage, slip->threshold = options_.smoother.problem.maxGapSeconds;
      }
    }
    addArcBlock(id, slip);
  }
}

// The parameter block of a new arc, its weak prior (the batch problem's: it pins each system's
// common shift) and, where it breaks an arc still in the window, a pending repair.
void WindowSmoother::addArcBlock(int id, std::optional<SlipDecisionRecord> slip) {
  const std::size_t known = fixedClass_.size();
  fixedClass_.resize(arcs_.size());
  std::iota(fixedClass_.begin() + static_cast<std::ptrdiff_t>(known), fixedClass_.end(), static_cast<int>(known));
  offsetToParent_.resize(arcs_.size(), 0);
  AmbiguityArc& arc = arcs_[id];
  problem_->AddParameterBlock(&arc.value, 1);
  activeArcs_.insert(id);
  ++stats_.arcs;
  addAmbiguityPrior(*problem_, arc, options_.smoother.problem.ambiguityPriorSigma);
  // No integer jump to or from a float-only arc, nor across a half-cycle flag's change.
  if (!slip || !options_.slipRepair || arc.floatOnly || arc.start == ArcStart::HalfCycle || arcs_[arc.previous].floatOnly) return;
  slip->sat = arc.sat;
  slip->signal = arc.code;
  slip->status = "new_arc";
  WindowSlip record;
  record.decision = *slip;
  record.epochIndex = arc.firstEpoch;
  slips_.push_back(record);
  pending_.push_back(PendingSlip{id, arc.previous, slips_.size() - 1});
}

// A new arc whose DD partner is an arc already solved takes the value that zeroes its carrier
// residuals at the predicted state (the median over its DDs): far closer than phase - code.
void WindowSmoother::initialiseNewArcs(const Slot& slot, const std::vector<int>& newArcs) {
  if (newArcs.empty()) return;
  const std::set<int> fresh(newArcs.begin(), newArcs.end());
  std::map<int, std::vector<double>> shifts;
  for (const auto& f : slot.factors) {
    if (f.kind != FactorKind::Carrier) continue;
    const bool a = fresh.count(f.arc) > 0, b = fresh.count(f.refArc) > 0;
    if (a == b) continue;  // both new (nothing to measure against) or both old
    const double r = evaluate(f).residual;  // m, predicted - observed
    if (a) shifts[f.arc].push_back(-r / arcs_[f.arc].wavelength);
    else shifts[f.refArc].push_back(r / arcs_[f.refArc].wavelength);
  }
  for (const auto& [id, s] : shifts) arcs_[id].value += median(s);
}

// Carriers of the head epoch beyond the threshold: a slip the pre-screens did not flag. Where
// most DDs of a signal are beyond it, their common reference slipped. Each slipped carrier
// starts a new arc at the head (the old arc ends one epoch before) and the head's carrier
// factors of that signal are rebuilt on the new arcs.
void WindowSmoother::detectSlips(Slot& head) {
  std::map<std::string, std::vector<std::pair<const FactorRecord*, double>>> bySignal;
  for (const auto& f : head.factors)
    if (f.kind == FactorKind::Carrier) bySignal[f.signal].push_back({&f, evaluate(f).normalized});
  std::set<std::pair<gnss::SatId, std::string>> slipped;
  std::map<std::pair<gnss::SatId, std::string>, double> statistic;
  for (const auto& [signal, dds] : bySignal) {
    std::vector<std::pair<const FactorRecord*, double>> beyond;
    for (const auto& d : dds)
      if (std::abs(d.second) > options_.slipThresholdSigma) beyond.push_back(d);
    if (beyond.empty()) continue;
    if (dds.size() >= 3 && 2 * beyond.size() > dds.size()) {
      const auto key = std::make_pair(beyond.front().first->ref, signal);
      slipped.insert(key);
      statistic[key] = median([&] {
        std::vector<double> v;
        for (const auto& d : beyond) v.push_back(std::abs(d.second));
        return v;
      }());
    } else {
      for (const auto& d : beyond) {
        const auto key = std::make_pair(d.first->sat, signal);
        slipped.insert(key);
        statistic[key] = d.second;
      }
    }
  }
  if (slipped.empty()) return;
  std::vector<int> newArcs;
  std::set<std::string> signals;
  for (auto& c : head.epoch.carriers) {
    const auto key = std::make_pair(c.sat, c.code);
    if (!slipped.count(key)) continue;
    const int old = head.arcOf.at(key);
    AmbiguityArc& oldArc = arcs_[old];
    if (oldArc.firstEpoch == head.index) continue;  // started here: nothing to break
    oldArc.lastEpoch = head.index - 1;  // this epoch is no longer the old arc's
    --oldArc.epochs;
    c.link = ArcLink::Break;
    const std::size_t before = arcs_.size();
    const int id = arcs_.observe(c, head.index, head.epoch.time);
    if (arcs_.size() == before) continue;
    head.arcOf[key] = id;
    newArcs.push_back(id);
    arcSpan_.resize(arcs_.size(), {head.epoch.time, head.epoch.time});
    if (window_.size() > 1) arcSpan_[static_cast<std::size_t>(old)].second = window_[window_.size() - 2]->epoch.time;
    signals.insert(c.code);
    arcs_[id].value = arcs_[old].value;  // until initialiseNewArcs measures it
    SlipDecisionRecord slip;
    slip.time = head.epoch.time;
    slip.detector = "window_residual";
    slip.statistic = statistic[key];
    slip.threshold = options_.slipThresholdSigma;
    addArcBlock(id, slip);
  }
  if (newArcs.empty()) return;
  // Rebuild the head's carrier factors of the affected signals on the new arcs.
  std::vector<FactorRecord> kept;
  for (const auto& f : head.factors) {
    if (f.kind == FactorKind::Carrier && signals.count(f.signal)) problem_->RemoveResidualBlock(f.block);
    else kept.push_back(f);
  }
  SessionEpoch affected;
  affected.time = head.epoch.time;
  affected.geometry = head.epoch.geometry;
  for (const auto& set : head.epoch.sets)
    if (set.observable == gnss::DdObservable::Carrier && signals.count(set.code)) affected.sets.push_back(set);
  for (auto& f : addGnssEpochFactors(*problem_, affected, head.index, gnssBlocks(head), losses_.losses(), head.arcOf,
                                     [this](int arc) { return &arcs_[arc].value; }))
    kept.push_back(f);
  head.factors = std::move(kept);
  initialiseNewArcs(head, newArcs);
  solve();
}

// A new arc of a carrier whose earlier arc is still in the window: where the jump between them is
// determined to a fraction of a cycle and close to an integer, the slip is repaired (the two arcs
// are held at that difference); an arc whose earlier one leaves the window undecided stays new.
namespace {
constexpr double kHeldVariance = 1e-4;  // cycles^2: a jump difference the holds determine (sigma 0.01;
                                        // four holds of 1e-3 cycles give 4e-6)
}  // namespace

void WindowSmoother::decidePendingSlips(const Linearization& lin) {
  const int headIndex = window_.back()->index;
  auto jumpOf = [&](const PendingSlip& p) { return arcs_[p.arc].value - arcs_[p.previous].value; };
  // Covariance of two jumps (new - old arcs).
  auto jumpCovariance = [&](const PendingSlip& p, const PendingSlip& q) {
    const double *a = &arcs_[p.arc].value, *b = &arcs_[p.previous].value;
    const double *c = &arcs_[q.arc].value, *d = &arcs_[q.previous].value;
    return lin.covariance(a, c) - lin.covariance(a, d) - lin.covariance(b, c) + lin.covariance(b, d);
  };
  auto record = [&](const PendingSlip& p, double jump, double sigma, std::optional<double> integer, const char* note) {
    WindowSlip& slip = slips_[p.slip];
    slip.decision.floatJumpCycles = jump;
    slip.decision.jumpSigmaCycles = sigma;
    slip.decision.note = note;
    if (!integer) return;
    if (options_.repairHook) options_.repairHook(p.arc, p.previous, *integer);
    addHold(p.arc, p.previous, *integer);
    holds_.back().slip = p.slip;
    join(p.arc, p.previous, std::llround(*integer));
    slip.decision.repairedCycles = std::llround(*integer);
    slip.decision.status = *integer == 0.0 ? "rejected" : "repaired";  // 0: no slip, the arc goes on
    slip.repairLatencyEpochs = headIndex - slip.epochIndex;
  };
  // The jumps determined to slipRepairMaxSigma are decided now, jointly and by the batch's rule
  // (arc_jumps.h resolveArcJumps: LAMBDA with the ratio test and success rate, and the model
  // test with the multipath floor); the others wait.
  std::vector<PendingSlip> open, determined;
  for (const auto& p : pending_) {
    if (!activeArcs_.count(p.arc) || !activeArcs_.count(p.previous)) continue;
    (std::sqrt(std::max(0.0, jumpCovariance(p, p))) > options_.slipRepairMaxSigma ? open : determined).push_back(p);
  }
  if (!determined.empty()) {
    const Eigen::Index n = static_cast<Eigen::Index>(determined.size());
    std::vector<ArcJump> jumps;
    Eigen::MatrixXd C(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const PendingSlip& p = determined[static_cast<std::size_t>(i)];
      for (Eigen::Index j = 0; j < n; ++j) C(i, j) = jumpCovariance(p, determined[static_cast<std::size_t>(j)]);
      jumps.push_back(ArcJump{p.previous, p.arc, jumpOf(p), std::sqrt(std::max(0.0, C(i, i))), std::nullopt});
    }
    // Both sides held (after a whole-sky outage the new arcs are fixed a few epochs on, the old
    // ones were before it): such a jump is determined to ~2e-3 cycles and C singular there, which
    // LAMBDA refuses; the model test alone decides it (within its bound of an integer). The
    // others go to LAMBDA jointly, in a covariance of their own.
    const double zModel = std::sqrt(chiSquareUpperQuantile(1, options_.slipModelFalseAlarm));
    std::vector<std::size_t> lambdaRows;
    for (std::size_t i = 0; i < jumps.size(); ++i)
      if (C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) >= kHeldVariance) lambdaRows.push_back(i);
    bool refused = false;
    if (!lambdaRows.empty()) {
      std::vector<ArcJump> sub;
      Eigen::MatrixXd Cs(static_cast<Eigen::Index>(lambdaRows.size()), static_cast<Eigen::Index>(lambdaRows.size()));
      for (std::size_t x = 0; x < lambdaRows.size(); ++x) {
        sub.push_back(jumps[lambdaRows[x]]);
        for (std::size_t y = 0; y < lambdaRows.size(); ++y)
          Cs(static_cast<Eigen::Index>(x), static_cast<Eigen::Index>(y)) =
              C(static_cast<Eigen::Index>(lambdaRows[x]), static_cast<Eigen::Index>(lambdaRows[y]));
      }
      const ArcJumpValidation v = resolveArcJumps(sub, Cs, arcs_, bands_, options_.slipValidation, options_.slipRepairMaxSigma,
                                                  options_.slipModelFalseAlarm, options_.slipJumpSigmaFloor);
      refused = v.reason.find("refused") != std::string::npos;  // a covariance LAMBDA refuses: wait an epoch
      for (std::size_t x = 0; x < lambdaRows.size(); ++x) jumps[lambdaRows[x]] = sub[x];
    }
    for (std::size_t i = 0; i < jumps.size(); ++i) {
      const ArcJump& j = jumps[i];
      const bool held = C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) < kHeldVariance;
      std::optional<double> integer;
      if (j.integer) integer = static_cast<double>(*j.integer);
      const double k = std::round(j.floatCycles);
      if (held && std::abs(j.floatCycles - k) <= zModel * std::hypot(j.sigma, options_.slipJumpSigmaFloor)) integer = k;
      record(determined[i], j.floatCycles, j.sigma, integer, "");
      // Not validated (or refused): it waits for a better-determined jump, while its arcs stay.
      if (!integer || (!held && refused)) open.push_back(determined[i]);
    }
  }
  // Every arc of a signal broken at once (a whole-sky outage): their jumps share the common shift
  // of the SD ambiguities, which no double difference sees, so none is determined alone. Their
  // differences to a pivot are: resolved jointly (LAMBDA, ratio and success rate), the pivot's own
  // jump rounded (any integer is as right in DD; note common_shift, as the batch's arc_jumps.h).
  std::map<std::string, std::vector<std::size_t>> byGroup;
  for (std::size_t i = 0; i < open.size(); ++i) byGroup[arcs_[open[i].arc].group()].push_back(i);
  std::set<std::size_t> decided;
  for (const auto& [group, members] : byGroup) {
    if (members.size() < 2) continue;
    const PendingSlip& pivot = open[members.front()];
    const Eigen::Index m = static_cast<Eigen::Index>(members.size()) - 1;
    Eigen::VectorXd d(m);
    Eigen::MatrixXd Q(m, m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const PendingSlip& pi = open[members[static_cast<std::size_t>(i) + 1]];
      d(i) = jumpOf(pi) - jumpOf(pivot);
      for (Eigen::Index j = 0; j < m; ++j) {
        const PendingSlip& pj = open[members[static_cast<std::size_t>(j) + 1]];
        Q(i, j) = jumpCovariance(pi, pj) - jumpCovariance(pi, pivot) - jumpCovariance(pivot, pj) +
                  jumpCovariance(pivot, pivot);
      }
    }
    if (Q.diagonal().maxCoeff() > options_.slipJointMaxSigma * options_.slipJointMaxSigma) continue;
    gnss::AmbiguityResolution r;
    if (Q.diagonal().maxCoeff() < kHeldVariance) {
      // Both sides already held, each within itself (after a tunnel the new arcs are fixed a few
      // epochs on, the old ones were before it): the differences are determined to ~2e-3 cycles
      // and Q is singular, which LAMBDA refuses. Integers where they are that close to one.
      if (((d.array() - d.array().round()).abs() > 0.05).any()) continue;
      r.fixed = true;
      r.integers = d.array().round().matrix();
      for (Eigen::Index i = 0; i < m; ++i) r.fixedIndices.push_back(static_cast<int>(i));
    } else {
      try {
        r = gnss::resolveAmbiguities(d, Q, options_.slipValidation);
      } catch (const Error&) {
        continue;
      }
    }
    if (!r.fixed) continue;
    const double pivotJump = jumpOf(pivot), pivotInteger = std::round(pivotJump);
    record(pivot, pivotJump, std::sqrt(std::max(0.0, jumpCovariance(pivot, pivot))), pivotInteger, "common_shift");
    decided.insert(members.front());
    for (std::size_t j = 0; j < r.fixedIndices.size(); ++j) {
      const std::size_t at = members[static_cast<std::size_t>(r.fixedIndices[j]) + 1];
      const PendingSlip& p = open[at];
      record(p, jumpOf(p), std::sqrt(std::max(0.0, Q(r.fixedIndices[j], r.fixedIndices[j]))),
             pivotInteger + r.integers(static_cast<Eigen::Index>(j)), "common_shift");
      decided.insert(at);
    }
  }
  pending_.clear();
  for (std::size_t i = 0; i < open.size(); ++i)
    if (!decided.count(i)) pending_.push_back(open[i]);
}

// Fix-and-hold over the arcs the head observes: per signal group, the class of arcs already held
// together with the most members is the reference; one arc of every other class (a class is held
// internally, so one DD ties all of it) is differenced against it and resolved.
bool WindowSmoother::resolveAmbiguities(const Linearization& lin) {
  const Slot& head = *window_.back();
  std::map<std::string, std::set<int>> byGroup;
  for (const auto& [key, arc] : head.arcOf)
    if (activeArcs_.count(arc) && !arcs_[arc].floatOnly) byGroup[arcs_[arc].group()].insert(arc);
  std::vector<DdAmbiguity> dds;
  bool anyHeld = false;
  auto longest = [&](const std::vector<int>& members) {
    return *std::max_element(members.begin(), members.end(),
                             [&](int x, int y) { return arcs_[x].epochs < arcs_[y].epochs; });
  };
  for (const auto& [group, members] : byGroup) {
    std::map<int, std::vector<int>> classes;
    for (const int arc : members) classes[classOf(arc)].push_back(arc);
    if (classes.size() < 2) continue;
    const std::vector<int>* refClass = nullptr;
    for (const auto& [root, c] : classes)
      if (!refClass || c.size() > refClass->size() ||
          (c.size() == refClass->size() && arcs_[longest(c)].epochs > arcs_[longest(*refClass)].epochs))
        refClass = &c;
    anyHeld = anyHeld || refClass->size() > 1;
    const int ref = longest(*refClass);
    for (const auto& [root, c] : classes)
      if (&c != refClass) dds.push_back(DdAmbiguity{longest(c), ref, 0, 0, std::nullopt});
  }
  if (dds.empty()) return false;
  const Eigen::Index m = static_cast<Eigen::Index>(dds.size());
  Eigen::VectorXd a(m);
  Eigen::MatrixXd Q(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double* ai = &arcs_[dds[static_cast<std::size_t>(i)].arc].value;
    const double* ri = &arcs_[dds[static_cast<std::size_t>(i)].refArc].value;
    a(i) = *ai - *ri;
    for (Eigen::Index j = 0; j < m; ++j) {
      const double* aj = &arcs_[dds[static_cast<std::size_t>(j)].arc].value;
      const double* rj = &arcs_[dds[static_cast<std::size_t>(j)].refArc].value;
      Q(i, j) = lin.covariance(ai, aj) - lin.covariance(ai, rj) - lin.covariance(ri, aj) + lin.covariance(ri, rj);
    }
  }
  gnss::AmbiguityResolutionOptions resolution = options_.smoother.resolution;
  if (anyHeld) resolution.minFixed = 1;  // adding a satellite to a held set: one DD may validate alone
  ++stats_.fixingAttempts;
  gnss::WideLaneFirstResolution r;
  try {
    r = gnss::resolveWideLaneFirst(a, Q, wideLanePairs(dds, arcs_, bands_), resolution);
  } catch (const Error&) {
    return false;  // a covariance LAMBDA refuses: stay float this epoch
  }
  if (!r.final.fixed) return false;
  ++stats_.fixingValidated;
  std::vector<std::size_t> added;
  for (std::size_t j = 0; j < r.final.fixedIndices.size(); ++j) {
    const DdAmbiguity& dd = dds[static_cast<std::size_t>(r.final.fixedIndices[j])];
    const double integer = r.final.integers(static_cast<Eigen::Index>(j));
    if (released_.count({dd.arc, dd.refArc, std::llround(integer)})) continue;  // the re-check released it
    addHold(dd.arc, dd.refArc, integer);
    added.push_back(holds_.size() - 1);
  }
  if (added.empty()) return false;
  solve();
  // Take the new holds back where the held head carriers do not agree with them.
  std::set<int> heldArcs;
  for (const std::size_t h : added) {
    heldArcs.insert(holds_[h].arc);
    heldArcs.insert(holds_[h].refArc);
  }
  bool agree = true;
  for (const auto& f : head.factors)
    if (f.kind == FactorKind::Carrier && (heldArcs.count(f.arc) || heldArcs.count(f.refArc)) &&
        std::abs(evaluate(f).normalized) > options_.smoother.fixedResidualLimit)
      agree = false;
  if (!agree) {
    for (auto it = added.rbegin(); it != added.rend(); ++it) {
      problem_->RemoveResidualBlock(holds_[*it].block);
      holds_.erase(holds_.begin() + static_cast<std::ptrdiff_t>(*it));
    }
    stats_.holdsTakenBack += added.size();
    solve();
    return true;
  }
  for (const std::size_t h : added) join(holds_[h].arc, holds_[h].refArc, std::llround(holds_[h].integer));
  stats_.holds += added.size();
  lastRatio_ = r.final.ratio;
  return true;
}

ceres::ResidualBlockId WindowSmoother::addHold(int arc, int refArc, double integer) {
  const double sigma = options_.smoother.problem.holdSigma;
  const ceres::ResidualBlockId block = problem_->AddResidualBlock(
      factors::DdAmbiguityHoldFactor::Create(integer, sigma), nullptr, &arcs_[arc].value, &arcs_[refArc].value);
  holds_.push_back(Hold{arc, refArc, block, integer, std::nullopt});
  return block;
}

}  // namespace slipguard::graph
