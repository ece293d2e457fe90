#include "slipguard/graph/session_observations.h"

#include "factors/satellite_range.h"
#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/gnss/atmosphere.h"
#include "slipguard/gnss/base_interpolation.h"
#include "slipguard/gnss/double_difference_pairing.h"
#include "slipguard/gnss/doppler_phase_screen.h"
#include "slipguard/gnss/ephemeris_store.h"
#include "slipguard/gnss/geometry_free_screen.h"
#include "slipguard/gnss/melbourne_wubbena_screen.h"
#include "slipguard/gnss/observation_stream.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/graph/session_antennas.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

namespace slipguard::graph {
namespace {

using gnss::GnssSystem;
using gnss::SatId;

// The satellite at its transmit time as seen by a receiver with epoch tag `tag`:
// t_tx(sat clock) = tag - P/c needs no receiver clock; GPST = that - dt_sat.
std::optional<gnss::SatelliteState> stateAtTransmit(const gnss::EphemerisStore& store,
                                                    const gnss::SatelliteObservation& obs, const GpsTime& tag) {
  const gnss::ObservationValue* code = nullptr;
  for (const auto& [name, value] : obs.values)
    if (name[0] == 'C' && value.valid() && value.value > 1e7 && value.value < 1e8) {
      code = &value;
      break;
    }
  if (!code) return std::nullopt;
  const GpsTime txSatClock = tag - code->value / constants::kSpeedOfLight;
  auto state = store.satelliteState(obs.sat, txSatClock);
  if (!state) return std::nullopt;
  return store.satelliteState(obs.sat, txSatClock - state->clockBias);
}

std::map<char, std::vector<char>> selectBands(const gnss::ObservationHeader& rover, const gnss::ObservationHeader& base,
                                              const std::string& systems, int frequencies) {
  auto tracks = [](const gnss::ObservationHeader& h, char system, char band) {
    // RINEX 2 files list their types under ' ' (all systems).
    for (char key : {system, ' '}) {
      const auto it = h.types.find(key);
      if (it == h.types.end()) continue;
      for (const auto& code : it->second)
        if (code.size() == 3 && code[0] == 'L' && code[1] == band) return true;
    }
    return false;
  };
  std::map<char, std::vector<char>> out;
  for (char system : systems) {
    for (char band : bandPriority(system))
      if (static_cast<int>(out[system].size()) < frequencies && tracks(rover, system, band) && tracks(base, system, band))
        out[system].push_back(band);
    if (out[system].empty()) out.erase(system);
  }
  return out;
}

bool usesBand(const std::map<char, std::vector<char>>& bands, char system, char band) {
  const auto it = bands.find(system);
  return it != bands.end() && std::find(it->second.begin(), it->second.end(), band) != it->second.end();
}

// GLONASS is left out of the single-point solution, which only starts the states: the other
// systems start them well, and adding R to `systems` then changes nothing but the GLONASS factors.
std::vector<gnss::GnssSystem> sppSystems(const std::string& systems) {
  std::vector<gnss::GnssSystem> out;
  for (char s : systems)
    if (s != 'R') out.push_back(static_cast<GnssSystem>(s));
  return out;
}

// GLONASS slot -> frequency channel from the broadcast ephemerides (RINEX nav) and the
// observation headers' GLONASS SLOT / FRQ #. A slot whose sources disagree is left out: which
// wavelength is right is unknown, and a wrong one would bias every DD of that satellite.
std::map<int, int> glonassChannels(const gnss::NavigationData& nav, const gnss::ObservationHeader& rover,
                                   const gnss::ObservationHeader& base) {
  std::map<int, int> out;
  std::set<int> conflicting;
  auto add = [&](int slot, int channel) {
    const auto [it, added] = out.emplace(slot, channel);
    if (!added && it->second != channel) conflicting.insert(slot);
  };
  for (const auto& g : nav.glonass) add(g.sat.prn, g.frequencyChannel);
  for (const auto* header : {&rover, &base})
    for (const auto& [slot, channel] : header->glonassChannels) add(slot, channel);
  for (const int slot : conflicting) out.erase(slot);
  return out;
}

CarrierSingleDifference carrierOf(const gnss::DoubleDifferenceSet& set, const SatId& sat,
                                  const gnss::ObservationEpoch& rover, const gnss::ObservationEpoch& base) {
  CarrierSingleDifference c;
  c.sat = sat;
  c.band = set.band;
  c.code = set.code;
  c.baseCode = set.baseCode;
  c.wavelength = set.wavelengthOf(sat);
  c.floatOnly = set.fdma;  // GLONASS FDMA: its arcs are never fixed nor repaired (double_difference.h)
  const auto* r = rover.find(sat)->find(set.code);
  const auto* b = base.find(sat)->find(set.baseCode);
  c.phaseCycles = r->value - b->value;
  c.lossOfLock = (r->lli & 1) || (b->lli & 1);
  c.halfCycle = (r->lli & 2) || (b->lli & 2);
  const auto* rc = rover.find(sat)->find("C" + set.code.substr(1));
  const auto* bc = base.find(sat)->find("C" + set.baseCode.substr(1));
  c.codeMetres = rc && bc ? rc->value - bc->value : std::numeric_limits<double>::quiet_NaN();
  // RINEX 2 files and some receivers give no Doppler: NaN, and the Doppler screen skips it.
  const auto* rd = rover.find(sat)->find("D" + set.code.substr(1));
  const auto* bd = base.find(sat)->find("D" + set.baseCode.substr(1));
  if (rd && bd) c.dopplerHz = rd->value - bd->value;
  return c;
}

// Records the first screen that flagged a carrier, and counts it.
void flag(CarrierSingleDifference& c, Session& session, const char* detector, double statistic, double threshold) {
  if (c.preScreen) return;
  c.preScreen = PreScreenFlag{detector, statistic, threshold};
  ++session.preScreenFlags[detector];
}

// A satellite's carriers and, where it has them, those of its system's first two bands.
struct SatelliteCarriers {
  std::vector<CarrierSingleDifference*> all;
  const CarrierSingleDifference* first = nullptr;
  const CarrierSingleDifference* second = nullptr;
};

std::map<SatId, SatelliteCarriers> carriersBySatellite(SessionEpoch& epoch, const Session& session) {
  std::map<SatId, SatelliteCarriers> bySat;
  for (auto& c : epoch.carriers) bySat[c.sat].all.push_back(&c);
  for (auto& [sat, s] : bySat) {
    const auto& bands = session.bands.at(sat.systemChar());
    if (bands.size() < 2) continue;
    for (const auto* c : s.all) {
      if (c->band == bands[0]) s.first = c;
      if (c->band == bands[1]) s.second = c;
    }
  }
  return bySat;
}

// Flags the carriers of every satellite whose geometry-free combination of its first two
// bands jumped since the previous epoch.
void screenGeometryFree(SessionEpoch& epoch, Session& session, gnss::GeometryFreeScreen& screen) {
  for (auto& [sat, s] : carriersBySatellite(epoch, session)) {
    const auto g = epoch.geometry.find(sat);
    if (!s.first || !s.second || g == epoch.geometry.end()) continue;
    const double gf = s.first->wavelength * s.first->phaseCycles - s.second->wavelength * s.second->phaseCycles;
    const auto jump = screen.test(sat, epoch.time, gf, g->second.elevation);
    if (jump && jump->slip)
      for (auto* c : s.all) flag(*c, session, "geometry_free", jump->statistic, jump->threshold);
  }
}

// Flags the carriers of every satellite whose Melbourne-Wubbena combination of its first two
// bands left the mean of its arc (both codes needed).
void screenMelbourneWubbena(SessionEpoch& epoch, Session& session, gnss::MelbourneWubbenaScreen& screen) {
  for (auto& [sat, s] : carriersBySatellite(epoch, session)) {
    const auto g = epoch.geometry.find(sat);
    if (!s.first || !s.second || g == epoch.geometry.end()) continue;
    if (!std::isfinite(s.first->codeMetres) || !std::isfinite(s.second->codeMetres)) continue;
    const gnss::DualBandSingleDifference sd{s.first->phaseCycles, s.second->phaseCycles, s.first->codeMetres,
                                            s.second->codeMetres, s.first->wavelength, s.second->wavelength};
    const auto jump = screen.test(sat, epoch.time, sd, g->second.elevation);
    if (jump && jump->slip)
      for (auto* c : s.all) flag(*c, session, "melbourne_wubbena", jump->statistic, jump->threshold);
  }
}

// Flags each carrier whose change since the previous epoch its Doppler does not explain.
void screenDoppler(SessionEpoch& epoch, Session& session, gnss::DopplerPhaseScreen& screen) {
  std::vector<gnss::DopplerPhaseSample> samples;
  std::vector<CarrierSingleDifference*> tested;
  for (auto& c : epoch.carriers) {
    const auto g = epoch.geometry.find(c.sat);
    if (g == epoch.geometry.end()) continue;
    samples.push_back({c.sat, c.code, c.phaseCycles, c.dopplerHz, c.wavelength, g->second.elevation});
    tested.push_back(&c);
  }
  const auto jumps = screen.testEpoch(epoch.time, samples);
  for (std::size_t i = 0; i < jumps.size(); ++i)
    if (jumps[i] && jumps[i]->slip) flag(*tested[i], session, "doppler", jumps[i]->statistic, jumps[i]->threshold);
}

}  // namespace

std::vector<char> bandPriority(char system) {
  switch (system) {
    case 'G':
    case 'J':
      return {'1', '2', '5'};
    case 'E':
      return {'1', '7', '5'};
    case 'C':
      return {'2', '7', '6'};
    case 'R':
      return {'1', '2'};  // G1, G2 (FDMA); the CDMA G3 is not used
    default:
      return {};
  }
}

// Everything a session reader holds between epochs: the ephemerides, both RINEX readers
// (streaming), the single-point positioning, the differencer and the pre-screens' running state.
struct SessionReader::State {
  State(const io::SolveConfig& config, WarningLog& warnings, const SessionReaderOptions& options)
      : nav(gnss::readRinexNavFiles(config.nav, &warnings)), store(nav) {
    // RINEX files or RTCM 3 / UBX files and streams (gnss/observation_stream.h). The RTCM week
    // comes from the navigation files (a replay) or the clock (live).
    gnss::ObservationStreamOptions o;
    const auto toe = store.toeSpan();
    o.approximate = toe ? toe->first : systemGpsTime();
    o.endAfterIdleS = config.streamTimeoutS;
    o.headerTimeoutS = config.streamHeaderTimeoutS;
    o.bytes.ggaIntervalS = config.ggaIntervalS;
    o.bytes.gga = options.gga;
    o.format = config.roverFormat;
    rover = gnss::openObservationSource(config.roverPaths(), o, warnings);
    o.format = config.baseFormat;
    o.needPosition = !config.basePositionEcef;
    o.endAfterIdleS = 0;  // the rover ends the run
    base = gnss::openObservationSource(config.basePaths(), o, warnings);
  }
  static GpsTime systemGpsTime() {
    const auto unix = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    const GpsTime t = GpsTime::fromCalendar(1980, 1, 6, 0, 0, 0) + (unix - 315964800.0);
    return t + gpsMinusUtcSeconds(t);
  }
  gnss::NavigationData nav;
  gnss::EphemerisStore store;
  std::unique_ptr<gnss::ObservationSource> rover, base;
  std::optional<gnss::SinglePointPositioning> spp;
  std::optional<gnss::DoubleDifferencer> differencer;
  std::optional<gnss::GeometryFreeScreen> gfScreen;
  std::optional<gnss::MelbourneWubbenaScreen> mwScreen;
  std::optional<gnss::DopplerPhaseScreen> dopplerScreen;
  std::optional<gnss::EpochPairReader> pairs;
  double timeTolerance = 0;
  Geodetic baseGeodetic;
  std::optional<Eigen::Vector3d> lastPosition;
  std::optional<GpsTime> previousTime;
  std::optional<GpsTime> lastBaseTime;
  double shortestStep = 1e9;
  bool anyEphemeris = false, anyCommonSatellite = false;
  std::vector<Eigen::Vector3d> baseSpp;  // the base's own SPP fixes, until checked
  bool baseChecked = false;
  std::optional<SessionAntennas> antennas;  // config antex:; absent without
};

// Median per axis of the base's SPP fixes.
static Eigen::Vector3d medianOf(std::vector<Eigen::Vector3d> fixes) {
  Eigen::Vector3d m;
  for (int axis = 0; axis < 3; ++axis) {
    std::nth_element(fixes.begin(), fixes.begin() + static_cast<std::ptrdiff_t>(fixes.size() / 2), fixes.end(),
                     [axis](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a[axis] < b[axis]; });
    m[axis] = fixes[fixes.size() / 2][axis];
  }
  return m;
}

SessionReader::SessionReader(const io::SolveConfig& config, WarningLog& warnings, const SessionReaderOptions& options)
    : config_(config), options_(options), warnings_(warnings) {
  auto state = std::make_unique<State>(config, warnings, options);
  State& s = *state;
  if (s.store.keplerCount() == 0)
    throw Error("no GPS/Galileo/BeiDou/QZSS ephemeris in the navigation file(s)", config.nav.front());
  session_.basePosition = config.basePositionEcef.value_or(s.base->header().approxPosition);
  session_.basePositionSource = config.basePositionEcef ? "config" : "header";
  if (session_.basePosition.norm() < 1.0)
    throw Error("base position unknown: the base file has no APPROX POSITION XYZ; give base_position_ecef or "
                "base_position_llh in the config",
                config.base);
  if (std::abs(ecefToGeodetic(session_.basePosition).h) > 1e5)
    throw Error("base position is not on the Earth (ellipsoidal height " +
                    std::to_string(ecefToGeodetic(session_.basePosition).h) + " m)",
                config.path);
  session_.bands = selectBands(s.rover->header(), s.base->header(), config.systems, config.frequencies);
  if (session_.bands.empty())
    throw Error("rover and base track no carrier phase in common of the systems " + config.systems, config.rover);
  if (session_.bands.size() == 1 && session_.bands.count('R'))
    throw Error("GLONASS alone is not supported (systems: " + config.systems +
                    "): its ambiguities stay float and the single-point solution that starts the states uses the "
                    "other systems; add G, E, C or J",
                config.path);
  session_.interval = s.rover->header().interval > 0 ? s.rover->header().interval : 0.0;

  gnss::SppOptions sppOptions;
  sppOptions.systems = sppSystems(config.systems);
  sppOptions.elevationMask = config.elevationMaskDeg * constants::kDegToRad;
  s.spp.emplace(s.store, s.nav.ionosphere, sppOptions);

  gnss::DoubleDifferenceOptions ddOptions;
  ddOptions.elevationMask = sppOptions.elevationMask;
  ddOptions.systems.clear();
  for (const auto& [system, bands] : session_.bands) ddOptions.systems += system;
  ddOptions.codeSigmaA = ddOptions.codeSigmaB = config.codeSigmaM;
  ddOptions.carrierSigmaA = ddOptions.carrierSigmaB = config.carrierSigmaM;
  ddOptions.dopplerSigmaA = ddOptions.dopplerSigmaB = config.dopplerSigmaMps;
  if (session_.bands.count('R')) ddOptions.glonassChannels = glonassChannels(s.nav, s.rover->header(), s.base->header());
  s.differencer.emplace(ddOptions);
  s.timeTolerance = ddOptions.timeTolerance;
  gnss::GeometryFreeScreenOptions gfOptions;
  gfOptions.carrierSigmaA = gfOptions.carrierSigmaB = config.carrierSigmaM;
  // Test across the same gaps that keep an arc open (a 30 s file is tested every epoch).
  gfOptions.maxGap = config.maxGapSeconds > 0 ? config.maxGapSeconds : 1.5 * std::max(s.rover->header().interval, 1.0);
  s.gfScreen.emplace(gfOptions);
  gnss::MelbourneWubbenaScreenOptions mwOptions;
  mwOptions.codeSigmaA = mwOptions.codeSigmaB = config.codeSigmaM;
  mwOptions.carrierSigmaA = mwOptions.carrierSigmaB = config.carrierSigmaM;
  mwOptions.maxGap = gfOptions.maxGap;
  s.mwScreen.emplace(mwOptions);
  gnss::DopplerPhaseScreenOptions dopplerOptions;
  dopplerOptions.carrierSigmaA = dopplerOptions.carrierSigmaB = config.carrierSigmaM;
  dopplerOptions.dopplerSigmaA = dopplerOptions.dopplerSigmaB = config.dopplerSigmaMps;
  dopplerOptions.maxGap = gfOptions.maxGap;
  s.dopplerScreen.emplace(dopplerOptions);

  s.baseGeodetic = ecefToGeodetic(session_.basePosition);
  session_.baseDeltaHen = config.baseDeltaHen.value_or(s.base->header().antennaDeltaHen);
  session_.roverDeltaHen = config.roverDeltaHen.value_or(s.rover->header().antennaDeltaHen);
  session_.baseArp = antennaReferencePoint(session_.basePosition, session_.baseDeltaHen);
  if (!config.antex.empty()) {
    s.antennas.emplace(config, s.rover->header(), s.base->header(), warnings);
    session_.roverAntenna = s.antennas->rover().name();
    session_.baseAntenna = s.antennas->base().name();
    if (s.antennas->rover().found()) session_.roverAntennaUsed = s.antennas->rover().antenna()->name();
    if (s.antennas->base().found()) session_.baseAntennaUsed = s.antennas->base().antenna()->name();
  }
  s.pairs.emplace(*s.rover, *s.base, ddOptions.timeTolerance);
  // A base slower than the rover (a CORS every 5-30 s): the rover epochs between its epochs get
  // the base's observations interpolated (gnss/base_interpolation.h), so every rover epoch is
  // solved and the rover's arcs go on between the base epochs.
  const double roverInterval = s.rover->header().interval, baseInterval = s.base->header().interval;
  // A live base (a stream): held with its age when behind the rover (gnss/double_difference_pairing.h).
  const bool liveBase = config.liveInput();
  if (liveBase) s.pairs->liveBase(config.baseWaitS, config.maxBaseAgeS);
  if ((roverInterval > 0 && baseInterval > 1.5 * roverInterval) || liveBase) {
    const Eigen::Vector3d basePosition = session_.basePosition;
    const gnss::EphemerisStore* store = &s.store;
    s.pairs->interpolateBase(
        [basePosition, store](const gnss::ObservationEpoch& before, const gnss::ObservationEpoch& after, const GpsTime& t) {
          return gnss::interpolateBaseEpoch(before, after, t, basePosition, *store);
        },
        kMaxBaseInterpolationGapS);
  }
  state_ = std::move(state);
}

SessionReader::~SessionReader() = default;

bool SessionReader::next(SessionEpoch& out) {
  State& s = *state_;
  Session& session = session_;
  gnss::ObservationEpoch r, b;
  while (s.pairs->next(r, b)) {
    if (options_.from && r.time - *options_.from < 0.0) continue;
    if (options_.to && r.time - *options_.to > 0.0) return false;
    SessionEpoch epoch;
    epoch.time = r.time;
    epoch.baseAgeSeconds = s.pairs->lastBaseAge() > 0 ? s.pairs->lastBaseAge() : r.time - b.time;
    if (options_.realTimeEphemerides) s.store.setReceivedBy(r.time);
    s.lastBaseTime = b.time;
    if (s.pairs->lastBaseAge() == 0) checkBasePosition(b);  // the base's own epochs, not interpolated ones
    if (s.previousTime) s.shortestStep = std::min(s.shortestStep, r.time - *s.previousTime);
    s.previousTime = r.time;
    const gnss::SppSolution fix = s.spp->solve(r, s.lastPosition);
    if (fix.valid) {
      epoch.sppValid = true;
      epoch.sppPosition = fix.position;
      s.lastPosition = fix.position;
      if (fix.velocityValid) {
        epoch.velocityValid = true;
        epoch.sppVelocity = fix.velocity;
      }
    } else {
      ++session.sppFailures;
      if (!s.lastPosition) continue;  // no position yet to compute elevations from
      epoch.sppPosition = *s.lastPosition;
    }
    const Geodetic roverGeodetic = ecefToGeodetic(epoch.sppPosition);

    std::map<SatId, double> elevations;
    for (const auto& sat : r.satellites) {
      const auto* atBase = b.find(sat.sat);
      if (session.bands.count(sat.sat.systemChar()) == 0) continue;
      const auto roverState = stateAtTransmit(s.store, sat, r.time);
      if (roverState) s.anyEphemeris = true;
      if (!roverState && options_.realTimeEphemerides && s.store.awaitingEphemeris(sat.sat, r.time)) {
        ++session.awaitingEphemeris;
        warnings_.warn(kWarnAwaitingEphemeris, sat.sat.toString() + " at " + r.time.toString(1) +
                                                   ": its ephemeris is broadcast later; not used until then");
      }
      if (!atBase || !roverState) continue;
      const auto baseState = stateAtTransmit(s.store, *atBase, b.time);
      if (!baseState) continue;
      s.anyCommonSatellite = true;
      SatelliteGeometry g;
      g.roverSat = roverState->position;
      g.roverSatVelocity = roverState->velocity;
      const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
      g.baseRange = factors::sagnacRange(baseState->position, session.baseArp.data());
      g.baseRangeRate = factors::sagnacRangeRate(baseState->position, baseState->velocity,
                                                 session.baseArp.data(), zero.data());
      if (s.antennas)
        s.antennas->apply(sat.sat.system, session.bands.at(sat.sat.systemChar()), epoch.sppPosition,
                          roverState->position, session.baseArp, baseState->position, g);
      g.elevation = azimuthElevation(epoch.sppPosition, roverState->position).elevation;
      const double baseElevation = azimuthElevation(session.basePosition, baseState->position).elevation;
      g.roverTroposphere = gnss::saastamoinenDelay(roverGeodetic, g.elevation);
      g.baseTroposphere = gnss::saastamoinenDelay(s.baseGeodetic, baseElevation);
      elevations[sat.sat] = g.elevation;
      epoch.geometry.emplace(sat.sat, g);
    }
    const auto dd = s.differencer->process(r, b, elevations);
    if (!dd) continue;
    for (const auto& sat : dd->withoutChannel)
      warnings_.warn(kWarnGlonassChannelUnknown, sat.toString() + " at " + r.time.toString(1) +
                                                     ": its frequency channel is unknown (none in the navigation "
                                                     "files and the observation headers' GLONASS SLOT / FRQ #, or "
                                                     "they disagree); left out");
    for (const auto& set : dd->sets) {
      if (!usesBand(session.bands, static_cast<char>(set.system), set.band)) continue;
      if (set.observable == gnss::DdObservable::Carrier) {
        epoch.carriers.push_back(carrierOf(set, set.reference, r, b));
        for (const auto& sat : set.sats) epoch.carriers.push_back(carrierOf(set, sat, r, b));
      }
      epoch.sets.push_back(set);
    }
    screenGeometryFree(epoch, session, *s.gfScreen);
    screenMelbourneWubbena(epoch, session, *s.mwScreen);
    screenDoppler(epoch, session, *s.dopplerScreen);
    if (epoch.sets.empty()) {
      ++session.epochsWithoutDd;
      continue;
    }
    ++delivered_;
    out = std::move(epoch);
    return true;
  }
  if (!options_.continueWithoutBase || !s.pairs->baseEnded() || !s.lastBaseTime) return false;
  // The base ended: the rover's epochs go on alone (SPP; the smoother flags them).
  if (!s.pairs->takeUnpairedRover(r) && !s.rover->next(r)) return false;
  if (session_.roverOnlyEpochs == 0)
    warnings_.warn("base_ended", "the base file ends at " + s.lastBaseTime->toString(1) +
                                     ": the rover's epochs from " + r.time.toString(1) + " on have no corrections");
  SessionEpoch epoch;
  epoch.time = r.time;
  epoch.roverOnly = true;
  epoch.baseAgeSeconds = r.time - *s.lastBaseTime;
  if (options_.realTimeEphemerides) s.store.setReceivedBy(r.time);
  const gnss::SppSolution fix = s.spp->solve(r, s.lastPosition);
  epoch.sppValid = fix.valid;
  epoch.sppSatellites = fix.satellitesUsed;
  epoch.sppPosition = fix.valid ? fix.position : s.lastPosition.value_or(Eigen::Vector3d::Zero());
  if (fix.valid) s.lastPosition = fix.position;
  if (fix.velocityValid) {
    epoch.velocityValid = true;
    epoch.sppVelocity = fix.velocity;
  }
  ++session_.roverOnlyEpochs;
  out = std::move(epoch);
  return true;
}

// The base's own SPP over its first epochs against the base position used: stops the session
// with both named where they are more than kMaxBaseSppOffsetM apart.
void SessionReader::checkBasePosition(const gnss::ObservationEpoch& base, bool last) {
  State& s = *state_;
  if (s.baseChecked) return;
  if (!last) {
    const gnss::SppSolution fix = s.spp->solve(base, s.baseSpp.empty() ? std::nullopt : std::optional<Eigen::Vector3d>(s.baseSpp.back()));
    if (fix.valid) s.baseSpp.push_back(fix.position);
    if (static_cast<int>(s.baseSpp.size()) < kBaseSppEpochs) return;
  }
  s.baseChecked = true;
  if (s.baseSpp.empty()) return;
  session_.baseSpp = medianOf(s.baseSpp);
  session_.baseSppEpochs = static_cast<int>(s.baseSpp.size());
  // The single-point solution is the antenna's: against the ARP (marker + DELTA H/E/N).
  session_.baseSppOffsetM = (session_.baseSpp - session_.baseArp).norm();
  if (session_.baseSppOffsetM <= kMaxBaseSppOffsetM) return;
  char text[400];
  const Geodetic g = ecefToGeodetic(session_.baseArp), p = ecefToGeodetic(session_.baseSpp);
  std::snprintf(text, sizeof text,
                "the base antenna (%s: lat %.7f, lon %.7f, h %.2f m) is %.1f m from the base's own single-point "
                "solution over its first %d epochs (lat %.7f, lon %.7f, h %.2f m): a wrong datum, a forgotten antenna "
                "height or another station's coordinates?",
                session_.basePositionSource == "config" ? "from the config" : "the base file's APPROX POSITION XYZ",
                g.lat * constants::kRadToDeg, g.lon * constants::kRadToDeg, g.h, session_.baseSppOffsetM,
                session_.baseSppEpochs, p.lat * constants::kRadToDeg, p.lon * constants::kRadToDeg, p.h);
  throw Error(text, session_.basePositionSource == "config" ? config_.path : config_.base);
}

std::size_t SessionReader::pairsRead() const { return state_->pairs->pairs(); }

std::optional<std::chrono::steady_clock::time_point> SessionReader::lastArrival() const {
  const auto r = state_->rover->arrivalOfLast(), b = state_->base->arrivalOfLast();
  if (r && b) return std::max(*r, *b);
  return r ? r : b;
}

std::vector<std::pair<std::string, const gnss::ObservationSource*>> SessionReader::sources() const {
  return {{"rover", state_->rover.get()}, {"base", state_->base.get()}};
}

std::size_t SessionReader::lateBasePairs() const { return state_->pairs->lateBasePairs(); }

const Session& SessionReader::finish() {
  State& s = *state_;
  checkBasePosition({}, true);  // a session shorter than kBaseSppEpochs: with what it had
  session_.roverEpochs = s.pairs->pairs() + s.pairs->unmatchedRoverEpochs();
  session_.pairedEpochs = s.pairs->pairs();
  session_.interpolatedBaseEpochs = s.pairs->interpolatedPairs();
  if (session_.interval <= 0) session_.interval = s.shortestStep < 1e9 ? s.shortestStep : 1.0;
  if (s.pairs->pairs() == 0)
    throw Error("rover and base have no epoch in common (within " + std::to_string(s.timeTolerance) +
                    " s): are they from the same session? (base: " + config_.base + ")",
                config_.rover);
  if (!s.anyEphemeris) {
    std::string span = "";
    if (const auto toe = s.store.toeSpan())
      span = " (ephemerides span " + toe->first.toCalendarString(0) + " to " + toe->second.toCalendarString(0) + " GPST)";
    throw Error("no broadcast ephemeris is valid at any epoch of the session" + span +
                    ": is the navigation file for another day?",
                config_.nav.front());
  }
  if (!s.anyCommonSatellite || delivered_ == 0)
    throw Error("rover and base have no satellite in common above the elevation mask with a usable signal of " +
                    config_.systems + " (" + std::to_string(s.pairs->pairs()) + " common epochs)",
                config_.rover);
  return session_;
}

Session readSession(const io::SolveConfig& config, WarningLog& warnings, const io::ProgressFn& progress) {
  SessionReader reader(config, warnings);
  SessionEpoch epoch;
  std::vector<SessionEpoch> epochs;
  while (reader.next(epoch)) {
    if (progress) progress("epochs", reader.pairsRead(), 0);
    epochs.push_back(std::move(epoch));
  }
  Session session = reader.finish();
  session.epochs = std::move(epochs);
  return session;
}

}  // namespace slipguard::graph
