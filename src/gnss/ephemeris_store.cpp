#include "slipguard/gnss/ephemeris_store.h"

#include "slipguard/gnss/rinex_nav.h"

#include <cmath>
#include <limits>

namespace slipguard::gnss {

void EphemerisStore::add(const NavigationData& nav) {
  for (const auto& e : nav.kepler) add(e);
  for (const auto& g : nav.glonass) add(g);
}

void EphemerisStore::add(const KeplerEphemeris& eph) {
  auto& list = kepler_[eph.sat];
  for (const auto& e : list)
    if (e.toe == eph.toe && e.iode == eph.iode && e.galileoNav == eph.galileoNav && e.af0 == eph.af0) return;
  list.push_back(eph);
}

void EphemerisStore::add(const GlonassEphemeris& eph) {
  auto& list = glonass_[eph.sat];
  for (const auto& g : list)
    if (g.toe == eph.toe && g.position == eph.position) return;
  list.push_back(eph);
}

std::optional<GpsTime> EphemerisStore::transmissionTimeOf(const KeplerEphemeris& eph) {
  if (!(eph.transmissionTime >= 0.0 && eph.transmissionTime < 604800.0)) return std::nullopt;
  double offset = eph.transmissionTime - eph.toeSeconds;  // both in the system's seconds of week
  if (offset > 302400.0) offset -= 604800.0;
  if (offset < -302400.0) offset += 604800.0;
  return eph.toe + offset;
}

bool EphemerisStore::received(const KeplerEphemeris& eph) const {
  if (!receivedBy_) return true;
  const auto sent = transmissionTimeOf(eph);
  return !sent || *sent - *receivedBy_ <= 0.0;  // unknown: cannot be gated
}

bool EphemerisStore::awaitingEphemeris(const SatId& sat, const GpsTime& t, GalileoNavType galileoType) const {
  if (!receivedBy_ || selectKepler(sat, t, galileoType)) return false;
  const auto it = kepler_.find(sat);
  if (it == kepler_.end()) return false;
  for (const auto& e : it->second)
    if (e.healthy() && std::fabs(t - e.toe) <= e.validityHalfWidth() && !received(e)) return true;
  return false;
}

const KeplerEphemeris* EphemerisStore::selectKepler(const SatId& sat, const GpsTime& t,
                                                    GalileoNavType galileoType) const {
  const auto it = kepler_.find(sat);
  if (it == kepler_.end()) return nullptr;
  const KeplerEphemeris* best = nullptr;
  const KeplerEphemeris* fallback = nullptr;
  double bestAge = std::numeric_limits<double>::infinity(), fallbackAge = bestAge;
  for (const auto& e : it->second) {
    const double age = std::fabs(t - e.toe);
    if (age > e.validityHalfWidth() || !e.healthy() || !received(e)) continue;
    const bool preferred = sat.system != GnssSystem::Galileo || e.galileoNav == galileoType;
    if (preferred && age < bestAge) best = &e, bestAge = age;
    if (!preferred && age < fallbackAge) fallback = &e, fallbackAge = age;
  }
  return best ? best : fallback;
}

const GlonassEphemeris* EphemerisStore::selectGlonass(const SatId& sat, const GpsTime& t) const {
  const auto it = glonass_.find(sat);
  if (it == glonass_.end()) return nullptr;
  const GlonassEphemeris* best = nullptr;
  double bestAge = std::numeric_limits<double>::infinity();
  for (const auto& g : it->second) {
    const double age = std::fabs(t - g.toe);
    if (age > GlonassEphemeris::kValidityHalfWidth || !g.healthy()) continue;
    if (age < bestAge) best = &g, bestAge = age;
  }
  return best;
}

std::optional<SatelliteState> EphemerisStore::satelliteState(const SatId& sat, const GpsTime& t,
                                                             GalileoNavType galileoType) const {
  if (sat.system == GnssSystem::Glonass) {
    if (const auto* g = selectGlonass(sat, t)) return glonassSatelliteState(*g, t);
    return std::nullopt;
  }
  if (const auto* e = selectKepler(sat, t, galileoType)) return keplerSatelliteState(*e, t);
  return std::nullopt;
}

std::vector<SatId> EphemerisStore::satellites() const {
  std::vector<SatId> out;
  for (const auto& [sat, list] : kepler_) out.push_back(sat);
  for (const auto& [sat, list] : glonass_) out.push_back(sat);
  return out;
}

std::size_t EphemerisStore::keplerCount() const {
  std::size_t n = 0;
  for (const auto& [sat, list] : kepler_) n += list.size();
  return n;
}

std::size_t EphemerisStore::glonassCount() const {
  std::size_t n = 0;
  for (const auto& [sat, list] : glonass_) n += list.size();
  return n;
}

std::optional<std::pair<GpsTime, GpsTime>> EphemerisStore::toeSpan() const {
  std::optional<std::pair<GpsTime, GpsTime>> span;
  const auto extend = [&](const GpsTime& t) {
    if (!span) span = std::make_pair(t, t);
    else {
      if (t < span->first) span->first = t;
      if (t > span->second) span->second = t;
    }
  };
  for (const auto& [sat, list] : kepler_)
    for (const auto& e : list) extend(e.toe);
  for (const auto& [sat, list] : glonass_)
    for (const auto& g : list) extend(g.toe);
  return span;
}

}  // namespace slipguard::gnss
