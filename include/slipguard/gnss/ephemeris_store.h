#pragma once
// All broadcast ephemerides of a run (several nav files merged), and the choice of which one
// to use for a satellite at a time: healthy, within its validity interval, nearest toe. For
// real-time processing (the sliding window) the store can be told what a receiver has heard by
// now (setReceivedBy): a Kepler ephemeris counts from its transmission time on, so a satellite
// whose first ephemeris is broadcast late is not used before, and a later toe is not used early.
#include "slipguard/gnss/ephemeris.h"
#include "slipguard/gnss/satellite_position.h"

#include <map>
#include <optional>
#include <vector>

namespace slipguard::gnss {

struct NavigationData;

class EphemerisStore {
 public:
  EphemerisStore() = default;
  explicit EphemerisStore(const NavigationData& nav) { add(nav); }

  /// Adds the ephemerides of `nav`; a record equal in sat, toe and IODE (and Galileo message
  /// type) to one already held is dropped.
  void add(const NavigationData& nav);
  void add(const KeplerEphemeris& eph);
  void add(const GlonassEphemeris& eph);

  /// The healthy ephemeris of `sat` whose toe is nearest to `t` and whose validity interval
  /// contains `t`; nullptr if none. For Galileo, `galileoType` is preferred (I/NAV for E1/E5b,
  /// F/NAV for E5a) and the other type used only when the preferred one is missing.
  const KeplerEphemeris* selectKepler(const SatId& sat, const GpsTime& t,
                                      GalileoNavType galileoType = GalileoNavType::INav) const;
  const GlonassEphemeris* selectGlonass(const SatId& sat, const GpsTime& t) const;

  /// From now on select only Kepler ephemerides transmitted at or before `t` (nullopt: all,
  /// the default: post-processing has every file from the start). GLONASS is not gated.
  void setReceivedBy(std::optional<GpsTime> t) { receivedBy_ = t; }
  /// True when no ephemeris of `sat` is selectable at `t` only because none valid then has been
  /// transmitted by the setReceivedBy time yet (a real-time receiver still waits for it).
  bool awaitingEphemeris(const SatId& sat, const GpsTime& t, GalileoNavType galileoType = GalileoNavType::INav) const;
  /// The transmission time of `eph` (GPST): the week of its toe, within half a week of it;
  /// nullopt when the file gives none in [0, 604800) s (RINEX writes 0.9999e9 for unknown).
  static std::optional<GpsTime> transmissionTimeOf(const KeplerEphemeris& eph);

  /// Position, velocity and clock of `sat` at the GPST transmit time `t`; nullopt when no
  /// usable ephemeris exists (unknown system, unhealthy, or out of validity).
  std::optional<SatelliteState> satelliteState(const SatId& sat, const GpsTime& t,
                                               GalileoNavType galileoType = GalileoNavType::INav) const;

  /// Satellites with at least one ephemeris.
  std::vector<SatId> satellites() const;
  std::size_t keplerCount() const;
  std::size_t glonassCount() const;
  /// Earliest and latest toe held (for "nav file for another day" messages); nullopt if empty.
  std::optional<std::pair<GpsTime, GpsTime>> toeSpan() const;

 private:
  std::map<SatId, std::vector<KeplerEphemeris>> kepler_;
  std::map<SatId, std::vector<GlonassEphemeris>> glonass_;
  std::optional<GpsTime> receivedBy_;
  bool received(const KeplerEphemeris& eph) const;
};

}  // namespace slipguard::gnss
