#include "slipguard/graph/chunk_arcs.h"

#include "slipguard/graph/batch_smoother.h"

#include <algorithm>
#include <map>
#include <tuple>

namespace slipguard::graph {

std::vector<ArcPiece> arcPiecesOf(const SessionProblem& problem, const SmootherResult& result) {
  const AmbiguityFixing& fixing = result.fixing;
  std::map<int, const DdAmbiguity*> ddOf;
  for (const auto& dd : fixing.dds) ddOf[dd.arc] = &dd;
  const auto& states = problem.states();
  std::vector<ArcPiece> pieces;
  pieces.reserve(problem.arcs().size());
  for (const auto& arc : problem.arcs()) {
    ArcPiece p;
    p.arc = arc.id;
    p.sat = arc.sat;
    p.code = arc.code;
    p.baseCode = arc.baseCode;
    p.firstEpoch = arc.firstEpoch;
    p.lastEpoch = arc.lastEpoch;
    p.first = states[static_cast<std::size_t>(arc.firstEpoch)].time;
    p.last = states[static_cast<std::size_t>(arc.lastEpoch)].time;
    p.start = toString(arc.start);
    p.fdma = arc.fdma();
    p.ref = fixing.refOf.empty() ? arc.id : fixing.refOf[static_cast<std::size_t>(arc.id)];
    const auto it = ddOf.find(arc.id);
    if (p.fdma) {
      // float only, no DD in cycles (writeAmbiguitiesCsv)
    } else if (it != ddOf.end()) {
      p.floatDd = it->second->floatValue;
      p.sigma = it->second->sigma;
      if (it->second->fixed) p.fixedDd = static_cast<long long>(*it->second->fixed);
      p.fixed = p.fixedDd.has_value();
    } else {
      p.floatDd = 0.0;  // the reference of its component
      p.sigma = 0.0;
      p.fixed = fixing.fixedArcs.count(arc.id) > 0;
      if (p.fixed) p.fixedDd = 0;
    }
    pieces.push_back(std::move(p));
  }
  // The repairs: a repaired slip's time lies inside the arc it was merged into.
  for (const auto& d : result.slips.decisions) {
    if (d.status != "repaired" || !d.repairedCycles) continue;
    for (auto& p : pieces)
      if (p.sat == d.sat && p.code == d.signal && d.time - p.first >= 0.0 && p.last - d.time >= 0.0)
        p.repairs.emplace_back(d.time, *d.repairedCycles);
  }
  return pieces;
}

long long repairsUpTo(const ArcPiece& piece, const GpsTime& t) {
  long long sum = 0;
  for (const auto& [time, cycles] : piece.repairs)
    if (t - time >= 0.0) sum += cycles;
  return sum;
}

void matchPieces(const std::vector<ArcPiece>& previous, std::vector<ArcPiece>& next, int& nextSessionArc) {
  using Carrier = std::tuple<gnss::SatId, std::string, std::string>;
  std::map<Carrier, std::vector<int>> byCarrier;
  for (std::size_t i = 0; i < previous.size(); ++i)
    byCarrier[{previous[i].sat, previous[i].code, previous[i].baseCode}].push_back(static_cast<int>(i));
  for (auto& p : next) {
    int best = -1;
    double bestSpan = -1;
    const auto it = byCarrier.find({p.sat, p.code, p.baseCode});
    if (it != byCarrier.end())
      for (const int i : it->second) {
        const ArcPiece& q = previous[static_cast<std::size_t>(i)];
        const GpsTime from = q.first - p.first >= 0.0 ? q.first : p.first;
        const GpsTime to = q.last - p.last <= 0.0 ? q.last : p.last;
        const double span = to - from;
        if (span >= 0.0 && span > bestSpan) best = i, bestSpan = span;
      }
    if (best < 0) {
      p.sessionArc = nextSessionArc++;
      p.offset = 0;
      p.previousPiece = -1;
      continue;
    }
    const ArcPiece& q = previous[static_cast<std::size_t>(best)];
    const GpsTime t = q.first - p.first >= 0.0 ? q.first : p.first;  // the first epoch both hold
    p.sessionArc = q.sessionArc;
    p.offset = q.offset + repairsUpTo(q, t) - repairsUpTo(p, t);
    p.previousPiece = best;
  }
}

ChunkAgreement compareIntegers(const std::vector<ArcPiece>& previous, const std::vector<ArcPiece>& next) {
  ChunkAgreement out;
  // Pieces fixed in both chunks, by (component in previous, component in next).
  std::map<std::pair<int, int>, std::vector<std::pair<const ArcPiece*, const ArcPiece*>>> groups;
  for (const auto& p : next) {
    if (p.previousPiece < 0) continue;
    ++out.shared;
    const ArcPiece& q = previous[static_cast<std::size_t>(p.previousPiece)];
    if (p.fixed && q.fixed && p.fixedDd && q.fixedDd) groups[{q.ref, p.ref}].push_back({&q, &p});
  }
  for (const auto& [key, members] : groups) {
    const auto w = [](const ArcPiece* a) { return *a->fixedDd - a->offset; };
    const auto& [q0, p0] = members.front();
    for (std::size_t i = 1; i < members.size(); ++i) {
      const auto& [q, p] = members[i];
      ++out.compared;
      const long long before = w(q) - w(q0), after = w(p) - w(p0);
      if (before == after) continue;
      ++out.disagreeing;
      if (out.examples.size() < 5)
        out.examples.push_back(p->sat.toString() + " " + p->code + " - " + p0->sat.toString() + " " + p0->code + ": " +
                               std::to_string(before) + " cycles in the earlier chunk, " + std::to_string(after) +
                               " in the later");
    }
  }
  return out;
}

}  // namespace slipguard::graph
