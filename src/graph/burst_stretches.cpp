#include "slipguard/graph/burst_stretches.h"

#include <cmath>
#include <map>
#include <tuple>

namespace slipguard::graph {
namespace {

bool startedByBreak(const AmbiguityArc& arc) {
  return arc.start == ArcStart::Split || arc.start == ArcStart::PreScreen || arc.start == ArcStart::LossOfLock;
}

// |normalized residual| of every carrier DD, by its (non-reference) satellite, code and epoch.
std::map<std::tuple<gnss::SatId, std::string, int>, double> carrierResiduals(const SessionProblem& problem) {
  std::map<std::tuple<gnss::SatId, std::string, int>, double> out;
  for (const auto& f : problem.factors())
    if (f.kind == FactorKind::Carrier) out[{f.sat, f.signal, f.epoch}] = std::abs(problem.evaluate(f).normalized);
  return out;
}

}  // namespace

std::vector<BurstStretch> findBurstStretches(const SessionProblem& problem, const BurstStretchOptions& options,
                                             double maxGapSeconds, const std::function<bool(int arc)>& undecided) {
  const auto& arcs = problem.arcs();
  const auto& states = problem.states();
  auto time = [&](int epoch) { return states[static_cast<std::size_t>(epoch)].time; };
  // Started by a break, tracked without a gap since the arc before, no GLONASS or float-only arc.
  auto breakFromPrevious = [&](const AmbiguityArc& arc) {
    if (arc.previous < 0 || !startedByBreak(arc) || arc.fdma() || arc.floatOnly) return false;
    const AmbiguityArc& before = arcs[arc.previous];
    return !before.floatOnly && time(arc.firstEpoch) - time(before.lastEpoch) <= maxGapSeconds + 1e-6;
  };
  auto isPiece = [&](const AmbiguityArc& arc) {
    return breakFromPrevious(arc) && time(arc.lastEpoch) - time(arc.firstEpoch) < options.maxPieceSeconds;
  };

  std::vector<BurstStretch> out;
  std::map<std::tuple<gnss::SatId, std::string, int>, double> residuals;  // filled at the first stretch
  for (const auto& after : arcs) {
    if (isPiece(after) || !breakFromPrevious(after) || !isPiece(arcs[after.previous])) continue;
    std::vector<int> pieces;  // latest first
    int at = after.previous;
    while (at >= 0 && isPiece(arcs[at])) {
      pieces.push_back(at);
      at = arcs[at].previous;
    }
    const AmbiguityArc& first = arcs[pieces.back()];
    if (time(after.firstEpoch) - time(first.firstEpoch) > options.maxStretchSeconds) continue;
    bool anyUndecided = undecided(after.id);
    for (const int p : pieces) anyUndecided = anyUndecided || undecided(p);
    if (!anyUndecided) continue;
    BurstStretch s;
    s.sat = after.sat;
    s.code = after.code;
    s.before = first.previous;
    s.firstEpoch = first.firstEpoch;
    s.lastEpoch = arcs[pieces.front()].lastEpoch;
    s.afterEpoch = after.firstEpoch;
    for (auto p = pieces.rbegin(); p != pieces.rend(); ++p) s.breakEpochs.push_back(arcs[*p].firstEpoch);
    s.breakEpochs.push_back(after.firstEpoch);
    // The burst's edges in the arcs around it.
    if (residuals.empty()) residuals = carrierResiduals(problem);
    auto shows = [&](int epoch) {
      const auto it = residuals.find({s.sat, s.code, epoch});
      return it != residuals.end() && it->second > options.edgeResidualSigmas;
    };
    const AmbiguityArc& before = arcs[s.before];
    while (s.firstEpoch - 1 >= before.firstEpoch + 1 && shows(s.firstEpoch - 1) &&
           time(first.firstEpoch) - time(s.firstEpoch - 1) <= options.maxPieceSeconds)
      --s.firstEpoch;
    while (s.afterEpoch + 1 <= after.lastEpoch && shows(s.afterEpoch) &&
           time(s.afterEpoch) - time(after.firstEpoch) < options.maxPieceSeconds)
      s.lastEpoch = s.afterEpoch++;
    out.push_back(s);
  }
  return out;
}

}  // namespace slipguard::graph
