#include "slipguard/gnss/base_interpolation.h"

#include "slipguard/core/constants.h"
#include "slipguard/gnss/atmosphere.h"

#include <cmath>
#include <optional>

namespace slipguard::gnss {
namespace {

// rho - c dt_sat (m) of `sat` received at `t` by a static antenna: the transmit time from the
// range itself (three iterations settle it to nanoseconds).
std::optional<double> geometricTerm(const EphemerisStore& ephemerides, const SatId& sat, const GpsTime& t,
                                    const Eigen::Vector3d& antenna) {
  double travel = 0.075;  // s, a MEO satellite's
  std::optional<SatelliteState> state;
  for (int i = 0; i < 3; ++i) {
    state = ephemerides.satelliteState(sat, t - travel);
    if (!state) return std::nullopt;
    state = ephemerides.satelliteState(sat, t - travel - state->clockBias);
    if (!state) return std::nullopt;
    travel = (state->position - antenna).norm() / constants::kSpeedOfLight;
  }
  return geometricRange(state->position, antenna) - constants::kSpeedOfLight * state->clockBias;
}

}  // namespace

ObservationEpoch interpolateBaseEpoch(const ObservationEpoch& before, const ObservationEpoch& after, const GpsTime& t,
                                      const Eigen::Vector3d& basePosition, const EphemerisStore& ephemerides) {
  ObservationEpoch out;
  out.time = t;
  out.flag = 0;
  const double span = after.time - before.time;
  const double w = span > 0 ? (t - before.time) / span : 0.0;  // weight of `after`
  for (const SatelliteObservation& b : after.satellites) {
    if (b.sat.system == GnssSystem::Glonass) continue;
    const SatelliteObservation* a = before.find(b.sat);
    if (!a) continue;
    const auto g0 = geometricTerm(ephemerides, b.sat, before.time, basePosition);
    const auto g1 = geometricTerm(ephemerides, b.sat, after.time, basePosition);
    const auto g = geometricTerm(ephemerides, b.sat, t, basePosition);
    if (!g0 || !g1 || !g) continue;
    SatelliteObservation s;
    s.sat = b.sat;
    for (const auto& [code, v1] : b.values) {
      const ObservationValue* v0 = a->find(code);
      if (!v0 || !v0->valid() || !v1.valid()) continue;
      ObservationValue v;
      v.ssi = static_cast<std::uint8_t>(std::lround((1 - w) * v0->ssi + w * v1.ssi));
      v.lli = static_cast<std::uint8_t>((v0->lli | v1.lli) & 2);
      switch (code[0]) {
        case 'C': v.value = (1 - w) * (v0->value - *g0) + w * (v1.value - *g1) + *g; break;
        case 'L': {
          if (v1.lli & 1) continue;  // a slip between the two base epochs
          if ((v0->lli ^ v1.lli) & 2) continue;
          const double f = carrierFrequency(b.sat.system, code);
          if (!(f > 0)) continue;
          const double lambda = constants::kSpeedOfLight / f;
          v.value = (1 - w) * (v0->value - *g0 / lambda) + w * (v1.value - *g1 / lambda) + *g / lambda;
          break;
        }
        default: v.value = (1 - w) * v0->value + w * v1.value; break;  // D, S
      }
      s.values[code] = v;
    }
    if (!s.values.empty()) out.satellites.push_back(std::move(s));
  }
  return out;
}

}  // namespace slipguard::gnss
