#include "slipguard/gnss/known_position_dd_truth.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/statistics.h"
#include "slipguard/gnss/atmosphere.h"

#include <algorithm>
#include <cmath>

namespace slipguard::gnss {

namespace {

constexpr double kSameEpoch = 1e-3;  // s

// Any code pseudorange of the satellite: it only dates the transmission (1 km is 3 us, a
// centimetre of orbit).
const ObservationValue* anyCode(const SatelliteObservation& s) {
  if (const ObservationValue* c = s.find("C1C")) return c;
  for (const auto& [code, v] : s.values)
    if (code[0] == 'C' && v.valid()) return &v;
  return nullptr;
}

// Range from the satellite at its transmit time (tag - P/c - satellite clock) to a static antenna.
std::optional<double> rangeAt(const EphemerisStore& ephemerides, const SatelliteObservation& s, const GpsTime& tag,
                              const Eigen::Vector3d& antenna) {
  const ObservationValue* code = anyCode(s);
  if (!code) return std::nullopt;
  GpsTime transmit = tag - code->value / constants::kSpeedOfLight;
  std::optional<SatelliteState> state = ephemerides.satelliteState(s.sat, transmit);
  if (!state) return std::nullopt;
  state = ephemerides.satelliteState(s.sat, transmit - state->clockBias);
  if (!state) return std::nullopt;
  return geometricRange(state->position, antenna);
}

std::map<std::string, double> phasesOf(const SatelliteObservation& s) {
  std::map<std::string, double> out;
  for (const auto& [code, v] : s.values)
    if (code[0] == 'L' && v.valid()) out[code] = v.value;
  return out;
}

}  // namespace

KnownPositionCarrierTruth::KnownPositionCarrierTruth(const std::vector<ObservationEpoch>& rover,
                                                     const std::vector<ObservationEpoch>& base,
                                                     const EphemerisStore& ephemerides,
                                                     const Eigen::Vector3d& roverPosition,
                                                     const Eigen::Vector3d& basePosition) {
  std::size_t b = 0;
  for (const ObservationEpoch& r : rover) {
    while (b < base.size() && base[b].time - r.time < -kSameEpoch) ++b;
    if (b == base.size()) break;
    if (std::abs(base[b].time - r.time) > kSameEpoch) continue;
    Epoch e;
    e.time = r.time;
    for (const SatelliteObservation& rs : r.satellites) {
      if (rs.sat.system == GnssSystem::Glonass) continue;  // FDMA: no DD in cycles
      const SatelliteObservation* bs = base[b].find(rs.sat);
      if (!bs) continue;
      const auto rr = rangeAt(ephemerides, rs, r.time, roverPosition);
      const auto rb = rangeAt(ephemerides, *bs, base[b].time, basePosition);
      if (!rr || !rb) continue;
      Satellite s;
      s.rangeSdMetres = *rr - *rb;
      s.roverPhase = phasesOf(rs);
      s.basePhase = phasesOf(*bs);
      e.satellites[rs.sat] = std::move(s);
    }
    if (!e.satellites.empty()) epochs_.push_back(std::move(e));
  }
}

std::optional<double> KnownPositionCarrierTruth::singleDifference(const SatId& sat, const std::string& roverCode,
                                                                  const std::string& baseCode, const GpsTime& t) const {
  const auto it = std::lower_bound(epochs_.begin(), epochs_.end(), t - kSameEpoch,
                                   [](const Epoch& e, const GpsTime& x) { return e.time < x; });
  if (it == epochs_.end() || std::abs(it->time - t) > kSameEpoch) return std::nullopt;
  const auto s = it->satellites.find(sat);
  if (s == it->satellites.end()) return std::nullopt;
  const auto r = s->second.roverPhase.find(roverCode), b = s->second.basePhase.find(baseCode);
  if (r == s->second.roverPhase.end() || b == s->second.basePhase.end()) return std::nullopt;
  const double lambda = constants::kSpeedOfLight / carrierFrequency(sat.system, roverCode);
  return r->second - b->second - s->second.rangeSdMetres / lambda;
}

std::optional<double> KnownPositionCarrierTruth::ddMedian(const SatId& sat, const std::string& roverCode,
                                                          const std::string& baseCode, const SatId& ref,
                                                          const std::string& refRoverCode, const std::string& refBaseCode,
                                                          const GpsTime& from, const GpsTime& to,
                                                          std::size_t* epochs) const {
  std::vector<double> dd;
  for (const Epoch& e : epochs_) {
    if (e.time - from < -kSameEpoch || e.time - to > kSameEpoch) continue;
    const auto a = singleDifference(sat, roverCode, baseCode, e.time);
    const auto r = singleDifference(ref, refRoverCode, refBaseCode, e.time);
    if (a && r) dd.push_back(*a - *r);
  }
  if (epochs) *epochs = dd.size();
  if (dd.empty()) return std::nullopt;
  return median(dd);
}

std::optional<long> KnownPositionCarrierTruth::ddInteger(const SatId& sat, const std::string& roverCode,
                                                         const std::string& baseCode, const SatId& ref,
                                                         const std::string& refRoverCode, const std::string& refBaseCode,
                                                         const GpsTime& from, const GpsTime& to, double maxFraction) const {
  const auto m = ddMedian(sat, roverCode, baseCode, ref, refRoverCode, refBaseCode, from, to);
  if (!m || std::abs(*m - std::round(*m)) >= maxFraction) return std::nullopt;
  return std::lround(*m);
}

io::DdTruth knownPositionDdTruth(const KnownPositionCarrierTruth& truth, const std::vector<io::SlipDecision>& decisions,
                                 double maxFraction) {
  return [&truth, decisions, maxFraction](const io::AmbiguityArcRow& arc, const io::AmbiguityArcRow& ref) -> std::optional<long> {
    // DESIGN's carrier codes pair with the same band across receivers; the two arcs' shared span,
    // cut at the first slip decision after either start.
    GpsTime from = std::max(arc.first, ref.first), to = std::min(arc.last, ref.last);
    for (const auto& d : decisions) {
      const bool onArc = d.sat == arc.sat && d.signal == arc.signal && d.time - arc.first > kSameEpoch;
      const bool onRef = d.sat == ref.sat && d.signal == ref.signal && d.time - ref.first > kSameEpoch;
      if ((onArc || onRef) && d.time - from > kSameEpoch) to = std::min(to, d.time - kSameEpoch);
    }
    if (to - from < -kSameEpoch) return std::nullopt;
    return truth.ddInteger(SatId::parse(arc.sat), arc.signal, arc.baseSignal, SatId::parse(ref.sat), ref.signal,
                           ref.baseSignal, from, to, maxFraction);
  };
}

}  // namespace slipguard::gnss
