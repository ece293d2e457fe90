#pragma once
// A base station that records less often than the rover (a CORS every 30 s, 15 s or 5 s against
// a rover at 1-20 Hz): its observations at a rover epoch between two of its own epochs t0 < t < t1.
// Per satellite and observable present at both, what is left after the geometry,
//   v(t) = obs(t) - (rho(t) - c dt_sat(t)) [/ lambda for a carrier],
// is smooth (the base's receiver clock, the atmosphere, the ambiguity, multipath) and is taken as
// linear between t0 and t1; the geometric term is computed at t exactly (broadcast orbit and
// clock, the transmit time found from the range, the Sagnac term) and added back. The base
// clock's departures from a line (a steered clock's millisecond jumps among them) are common to
// every satellite of the base and cancel in the double differences; what does not cancel is the
// curvature of the atmosphere and of the broadcast clock error over the gap, millimetres over 30 s.
// A carrier whose t1 value has LLI bit 0 (a slip between) is left out (the rover's arc then
// breaks there, as it would at the base), and one whose bit 1 (half cycle) changes between the
// two (the receiver resolved it: a half-cycle step); bit 1 at both ends is kept. Each time's
// geometry uses the broadcast record selected for it, as the rover's does (one record for all
// three, tried against a new record's jump within the interval, made sim_drive_a's 30 s base
// worse: 4.96 against 3.93 mm horizontal RMS; not understood, left so). Doppler and
// signal strength are interpolated as they are. GLONASS is left out (a wavelength per channel,
// which the observations alone do not give).
#include "slipguard/gnss/ephemeris_store.h"
#include "slipguard/gnss/types.h"

#include <Eigen/Core>

namespace slipguard::gnss {

/// The base's epoch at `t` (before.time < t < after.time) from its epochs around it, at the base
/// antenna `basePosition` (ECEF). Satellites without an ephemeris at t are left out. With
/// `before` and `after` the same epoch, it is held: v constant, the geometry moved to t (a rover
/// epoch after the base's last, or before its first).
ObservationEpoch interpolateBaseEpoch(const ObservationEpoch& before, const ObservationEpoch& after, const GpsTime& t,
                                      const Eigen::Vector3d& basePosition, const EphemerisStore& ephemerides);

}  // namespace slipguard::gnss
