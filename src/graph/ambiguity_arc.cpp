#include "slipguard/graph/ambiguity_arc.h"

#include <cmath>

namespace slipguard::graph {

const char* toString(ArcStart start) {
  switch (start) {
    case ArcStart::First: return "first";
    case ArcStart::LossOfLock: return "lli";
    case ArcStart::PreScreen: return "pre_screen";
    case ArcStart::Gap: return "gap";
    case ArcStart::Split: return "split";
    case ArcStart::HalfCycle: return "half_cycle";
  }
  return "?";
}

int AmbiguityArcs::observe(const CarrierSingleDifference& carrier, int epoch, const GpsTime& t) {
  const Key key{carrier.sat, carrier.code, carrier.baseCode};
  auto it = open_.find(key);
  std::optional<ArcStart> start;
  if (it == open_.end()) start = ArcStart::First;
  else if (carrier.link == ArcLink::Break) start = ArcStart::Split;
  else if (carrier.halfCycle != arcs_[static_cast<std::size_t>(it->second.arc)].halfCycleFlagged) start = ArcStart::HalfCycle;
  else if (carrier.link == ArcLink::Continue) start = std::nullopt;
  else if (carrier.lossOfLock) start = ArcStart::LossOfLock;
  else if (carrier.preScreen) start = ArcStart::PreScreen;
  else if (it->second.lastEpoch != epoch - 1 || t - it->second.lastTime > maxGap_) start = ArcStart::Gap;
  if (start) {
    AmbiguityArc arc;
    arc.id = static_cast<int>(arcs_.size());
    arc.sat = carrier.sat;
    arc.band = carrier.band;
    arc.code = carrier.code;
    arc.baseCode = carrier.baseCode;
    arc.wavelength = carrier.wavelength;
    arc.start = *start;
    if (*start == ArcStart::PreScreen) arc.preScreen = carrier.preScreen;
    if (it != open_.end()) arc.previous = it->second.arc;
    arc.floatOnly = carrier.floatOnly || carrier.halfCycle;
    arc.halfCycleFlagged = carrier.halfCycle;
    arc.firstEpoch = epoch;
    arcs_.push_back(arc);
    it = open_.insert_or_assign(key, Open{arc.id, epoch, t}).first;
  }
  AmbiguityArc& arc = arcs_[static_cast<std::size_t>(it->second.arc)];
  arc.lastEpoch = epoch;
  ++arc.epochs;
  if (std::isfinite(carrier.codeMetres)) {
    arc.initialSum += carrier.phaseCycles - carrier.codeMetres / carrier.wavelength;
    ++arc.initialCount;
  }
  it->second.lastEpoch = epoch;
  it->second.lastTime = t;
  return arc.id;
}

}  // namespace slipguard::graph
