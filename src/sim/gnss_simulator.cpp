#include "slipguard/sim/gnss_simulator.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/gnss/atmosphere.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "slipguard/sim/imu_cluster_simulator.h"
#include "slipguard/sim/imu_kinematics.h"
#include "slipguard/sim/seeds.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <random>

namespace slipguard::sim {
namespace {

using constants::kSpeedOfLight;

struct SatGeometry {
  bool ok = false;
  gnss::SatelliteState state;
  double range = 0.0, rangeRate = 0.0;
  AzimuthElevation azel;
  const gnss::KeplerEphemeris* eph = nullptr;
};

struct ArcState {
  bool tracked = false, everTracked = false;
  std::vector<long> ambiguity;            // per carrier
  std::vector<double> mpCode, mpPhase;    // unit-variance Gauss-Markov states per carrier
  double burstLeft = 0.0;                 // s of the current multipath burst (rover)
  std::vector<double> burstCode, burstPhase;  // its unit-variance states (1 s correlation) per carrier
};

struct Receiver {
  bool rover = false;
  double clock0 = 0.0, clockDrift = 0.0;  // s, s/s
  std::map<char, std::vector<double>> phaseOffset;  // fractional cycles per carrier
  std::map<gnss::SatId, ArcState> arcs;
  std::mt19937_64 rng;
  std::mt19937_64 burstRng;  // multipath bursts: a stream of their own, the other noise unchanged
  std::mt19937_64 tropoRng;  // the residual wet delay: likewise
  double wetZenith = 0.0;    // residual zenith wet delay (m), a random walk
};

struct PendingSlip {
  std::size_t epoch = 0;
  bool listed = false;
  ListedSlip listedSlip;
  double satFraction = 0.0, bandFraction = 0.0;
  bool allBands = false;
  long cycles = 0;
  bool lli = false;
};

bool inSector(double az, double from, double to) { return from <= to ? (az >= from && az <= to) : (az >= from || az <= to); }

std::string code(char type, const std::string& carrier) { return std::string(1, type) + carrier.substr(1); }

long drawAmbiguity(std::mt19937_64& rng) { return std::uniform_int_distribution<long>(-500, 500)(rng); }

}  // namespace

GnssSimulator::GnssSimulator(const Scenario& scenario, const Trajectory& trajectory, const gnss::EphemerisStore& ephemerides,
                             const gnss::IonosphereCoefficients& ionosphere)
    : scenario_(scenario), trajectory_(trajectory), ephemerides_(ephemerides), ionosphere_(ionosphere) {
  for (const gnss::SatId& sat : ephemerides_.satellites()) {
    const char sys = sat.systemChar();
    if (std::find(scenario.gnss.systems.begin(), scenario.gnss.systems.end(), sys) == scenario.gnss.systems.end()) continue;
    const gnss::KeplerEphemeris* eph = ephemerides_.selectKepler(sat, scenario.start);
    if (eph && eph->isBeidouGeo()) continue;  // GEO: no MEO-like geometry, left out as in sim_drive_a
    satellites_.push_back(sat);
  }
  for (const ListedSlip& s : scenario.listed_slips) {
    const gnss::SatId sat = gnss::SatId::parse(s.sat);
    const auto bands = scenario.gnss.bands.find(sat.systemChar());
    if (bands == scenario.gnss.bands.end() ||
        std::find(bands->second.begin(), bands->second.end(), s.signal) == bands->second.end())
      throw Error("slips.listed: " + s.sat + " has no simulated carrier " + s.signal, scenario.path);
  }
}

GnssRunSummary GnssSimulator::run(const std::string& roverPath, const std::string& basePath,
                                  const io::ProgressFn& progress) {
  const Scenario& sc = scenario_;
  const GnssSpec& g = sc.gnss;
  GnssRunSummary summary;
  slips_.clear();
  ambiguities_.clear();
  wetDelays_.clear();
  ionosphereTruth_.clear();
  const bool wetDelay = g.tropo_residual_m > 0.0 || g.tropo_wet_sigma_m > 0.0 || g.tropo_wet_walk_m_per_sqrt_h > 0.0;

  const auto periodUs = static_cast<std::int64_t>(std::llround(1e6 / g.rate_hz));
  const auto endUs = static_cast<std::int64_t>(std::llround(sc.duration_s * 1e6));
  const std::size_t epochCount = static_cast<std::size_t>(endUs / periodUs) + 1;
  const double dt = periodUs * 1e-6;

  // Receivers: rover (index 0) and base (1), each with its own clock and phase offsets.
  Receiver receivers[2];
  for (int r = 0; r < 2; ++r) {
    Receiver& rx = receivers[r];
    rx.rover = r == 0;
    rx.rng.seed(streamSeed(sc.seed, kSeedGnssNoise, static_cast<std::uint64_t>(r)));
    rx.burstRng.seed(streamSeed(sc.seed, kSeedMultipathBursts, static_cast<std::uint64_t>(r)));
    rx.tropoRng.seed(streamSeed(sc.seed, kSeedTroposphere, static_cast<std::uint64_t>(r)));
    if (g.tropo_wet_sigma_m > 0.0) rx.wetZenith = g.tropo_wet_sigma_m * std::normal_distribution<double>(0.0, 1.0)(rx.tropoRng);
    std::mt19937_64 clockRng(streamSeed(sc.seed, kSeedClock, static_cast<std::uint64_t>(r)));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    rx.clock0 = 1e-4 * u(clockRng);
    rx.clockDrift = g.receiver_clock_drift * u(clockRng);
    for (const auto& [sys, carriers] : g.bands)
      for (std::size_t b = 0; b < carriers.size(); ++b) rx.phaseOffset[sys].push_back(0.5 * (u(clockRng) + 1.0));
  }

  // Slips: listed ones at the first epoch at or after their time; random ones drawn up front
  // (epoch, which satellite as a fraction of those tracked, carriers, size, LLI).
  std::vector<PendingSlip> pending;
  for (const ListedSlip& l : sc.listed_slips) {
    PendingSlip p;
    p.listed = true;
    p.listedSlip = l;
    p.epoch = static_cast<std::size_t>(std::ceil(l.time_s * g.rate_hz - 1e-9));
    if (p.epoch < epochCount) pending.push_back(p);
  }
  {
    const RandomSlips& r = sc.random_slips;
    std::mt19937_64 rng(streamSeed(sc.seed, kSeedSlips));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const auto firstEpoch = static_cast<std::size_t>(std::ceil(std::max(r.start_s, dt) * g.rate_hz - 1e-9));
    const auto lastEpoch = std::min(epochCount - 1, static_cast<std::size_t>(std::floor(r.end_s * g.rate_hz + 1e-9)));
    for (int i = 0; i < r.count && firstEpoch <= lastEpoch; ++i) {
      PendingSlip p;
      p.epoch = firstEpoch + static_cast<std::size_t>(u01(rng) * static_cast<double>(lastEpoch - firstEpoch + 1));
      p.epoch = std::min(p.epoch, lastEpoch);
      p.satFraction = u01(rng);
      p.bandFraction = u01(rng);
      p.allBands = u01(rng) < r.both_bands_probability;
      p.cycles = std::uniform_int_distribution<long>(1, r.max_cycles)(rng) * (u01(rng) < 0.5 ? -1 : 1);
      p.lli = u01(rng) < r.lli_probability;
      pending.push_back(p);
    }
  }
  std::stable_sort(pending.begin(), pending.end(), [](const PendingSlip& a, const PendingSlip& b) { return a.epoch < b.epoch; });
  std::size_t nextSlip = 0;

  // Rover-only ionospheric residual gain per satellite, fixed for the run.
  std::map<gnss::SatId, double> ionoGain;
  {
    std::mt19937_64 rng(streamSeed(sc.seed, kSeedGnssNoise, 99));
    std::normal_distribution<double> n01(0.0, 1.0);
    for (const auto& sat : satellites_) ionoGain[sat] = n01(rng);
  }

  gnss::ObservationHeader header;
  header.version = 3.04;
  header.fileSystem = 'M';
  header.receiverType = "SLIPGUARD SIMULATOR";
  header.antennaType = "SIMULATED";
  header.interval = dt;
  header.firstObservation = sc.start;
  for (const auto& [sys, carriers] : g.bands) {
    if (std::find(g.systems.begin(), g.systems.end(), sys) == g.systems.end()) continue;
    for (const auto& carrier : carriers)
      for (char type : {'C', 'L', 'D', 'S'}) header.types[sys].push_back(code(type, carrier));
  }
  gnss::ObservationHeader roverHeader = header, baseHeader = header;
  roverHeader.markerName = "ROVR";
  roverHeader.approxPosition = trajectory_.at(0.0).position;
  baseHeader.markerName = "BASE";
  baseHeader.approxPosition = sc.base_ecef;
  gnss::RinexObsWriter roverWriter(roverPath, roverHeader, "slipguard simulate");
  gnss::RinexObsWriter baseWriter(basePath, baseHeader, "slipguard simulate");

  const double mpPhi = std::exp(-dt / g.multipath_tau_s), mpDrive = std::sqrt(1.0 - mpPhi * mpPhi);
  const double burstPhi = std::exp(-dt / 1.0), burstDrive = std::sqrt(1.0 - burstPhi * burstPhi);
  const double burstStart = g.multipath_bursts_per_min / 60.0 * dt;  // probability per epoch and satellite
  const double wetStep = g.tropo_wet_walk_m_per_sqrt_h * std::sqrt(dt / 3600.0);  // per epoch, 1 sigma
  std::normal_distribution<double> wetN01(0.0, 1.0);  // its own (a distribution may keep a draw of its engine)
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::map<gnss::SatId, bool> roverSeen;

  for (std::size_t k = 0; k < epochCount; ++k) {
    if (progress) progress("gnss", k, epochCount);
    const std::int64_t us = static_cast<std::int64_t>(k) * periodUs;
    const GpsTime tag = addMicroseconds(sc.start, us);
    const double tRel = static_cast<double>(us) * 1e-6;
    Eigen::Vector3d roverPosition = Eigen::Vector3d::Zero();
    std::map<gnss::SatId, std::pair<double, double>> ionoAt;  // (rover, base) L1 delay of this epoch

    for (int r = 0; r < 2; ++r) {
      Receiver& rx = receivers[r];
      if (k > 0 && wetStep > 0.0) rx.wetZenith += wetStep * wetN01(rx.tropoRng);
      const double clock = rx.clock0 + rx.clockDrift * tRel;
      const GpsTime reception = tag - clock;  // the tag runs ahead of GPST by the clock offset
      Eigen::Vector3d pos = sc.base_ecef, vel = Eigen::Vector3d::Zero();
      if (rx.rover) {
        pointOnBoard(trajectory_.at(tRel - clock), sc.board.lever_arm_antenna_m, pos, vel);
        roverPosition = pos;
      }
      const Geodetic llh = ecefToGeodetic(pos);
      const double baselineKm = (roverPosition - sc.base_ecef).norm() * 1e-3;

      // Geometry and tracking for every satellite.
      std::vector<std::pair<gnss::SatId, SatGeometry>> visible;
      for (const gnss::SatId& sat : satellites_) {
        SatGeometry geo;
        double tau = 0.075;
        for (int it = 0; it < 3; ++it) {
          const auto state = ephemerides_.satelliteState(sat, reception - tau);
          if (!state) break;
          geo.state = *state;
          geo.range = gnss::geometricRange(state->position, pos);
          tau = geo.range / kSpeedOfLight;
          geo.ok = true;
        }
        ArcState& arc = rx.arcs[sat];
        bool observed = geo.ok;
        if (observed) {
          geo.azel = azimuthElevation(pos, geo.state.position);
          observed = geo.azel.elevation >= g.elevation_mask_rad;
        }
        if (observed && rx.rover) {
          for (const OutageSpec& o : sc.outages) {
            if (tRel < o.start_s || tRel >= o.start_s + o.duration_s) continue;
            if (o.all || (geo.azel.elevation < o.below_elevation_rad &&
                          inSector(geo.azel.azimuth, o.azimuth_from_rad, o.azimuth_to_rad)))
              observed = false;
          }
        }
        if (!observed) {
          arc.tracked = false;
          continue;
        }
        geo.eph = ephemerides_.selectKepler(sat, reception - tau);
        const Eigen::Vector3d los = (geo.state.position - pos).normalized();
        const Eigen::Vector3d& xs = geo.state.position;
        const Eigen::Vector3d& vs = geo.state.velocity;
        // d/dt_r of |r_s(t_r - rho/c) - r_r(t_r)|: rho_dot = e.(v_s (1 - rho_dot/c) - v_r), so
        // rho_dot = e.(v_s - v_r) / (1 + e.v_s / c) (the satellite's motion during the flight
        // time is ~1 cm/s); plus the rate of the Sagnac term omega_e (x_s y_r - y_s x_r) / c.
        geo.rangeRate = los.dot(vs - vel) / (1.0 + los.dot(vs) / kSpeedOfLight) +
                        constants::kEarthRotationRate / kSpeedOfLight *
                            (vs.x() * pos.y() + xs.x() * vel.y() - vs.y() * pos.x() - xs.y() * vel.x());
        // The antenna's phase centre at ARP + PCO: the range shortens by PCO . e (ENU; ANTEX 1.4
        // section 3 without PCV).
        const Eigen::Vector3d& pco = rx.rover ? g.rover_pco_enu_m : g.base_pco_enu_m;
        if (!pco.isZero()) {
          const double el = geo.azel.elevation, az = geo.azel.azimuth;
          geo.range -= pco.dot(Eigen::Vector3d(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)));
        }
        visible.emplace_back(sat, geo);
      }

      // Arcs: a satellite that was not tracked at the previous epoch starts a new arc with new
      // ambiguities; if it had been tracked before, that is a re-acquisition (LLI set).
      std::map<gnss::SatId, std::vector<std::uint8_t>> lli;
      std::vector<gnss::SatId> continuing;
      for (auto& [sat, geo] : visible) {
        ArcState& arc = rx.arcs[sat];
        const std::vector<std::string>& carriers = g.bands.at(sat.systemChar());
        lli[sat].assign(carriers.size(), 0);
        if (!arc.tracked) {
          std::vector<long> fresh(carriers.size());
          for (auto& n : fresh) n = drawAmbiguity(rx.rng);
          if (arc.everTracked) {
            for (std::size_t b = 0; b < carriers.size(); ++b) {
              lli[sat][b] = 1;
              if (rx.rover) slips_.push_back({tag, sat.toString(), carriers[b], fresh[b] - arc.ambiguity[b], true, "reacquisition"});
            }
            if (rx.rover) ++summary.reacquisitions;
          } else {
            arc.mpCode.resize(carriers.size());
            arc.mpPhase.resize(carriers.size());
            for (auto& z : arc.mpCode) z = n01(rx.rng);
            for (auto& z : arc.mpPhase) z = n01(rx.rng);
          }
          arc.ambiguity = fresh;
          arc.tracked = arc.everTracked = true;
          for (std::size_t b = 0; b < carriers.size(); ++b)
            ambiguities_.push_back({tag, rx.rover ? "rover" : "base", sat.toString(), carriers[b], fresh[b]});
        } else {
          continuing.push_back(sat);
        }
      }

      // Injected slips (rover): only on satellites tracking since the previous epoch.
      if (rx.rover) {
        while (nextSlip < pending.size() && pending[nextSlip].epoch < k) ++nextSlip;
        for (std::size_t i = nextSlip; i < pending.size() && pending[i].epoch == k; ++i) {
          const PendingSlip& p = pending[i];
          gnss::SatId sat;
          std::vector<std::size_t> bandsHit;
          const std::vector<std::string>* carriers = nullptr;
          if (p.listed) {
            sat = gnss::SatId::parse(p.listedSlip.sat);
            if (std::find(continuing.begin(), continuing.end(), sat) == continuing.end()) {
              std::cerr << "simulate: listed slip on " << p.listedSlip.sat << " at " << p.listedSlip.time_s
                        << " s skipped: the satellite is not tracked then\n";
              ++summary.skippedListedSlips;
              continue;
            }
            carriers = &g.bands.at(sat.systemChar());
            bandsHit.push_back(static_cast<std::size_t>(
                std::find(carriers->begin(), carriers->end(), p.listedSlip.signal) - carriers->begin()));
          } else {
            if (continuing.empty()) continue;
            sat = continuing[std::min(continuing.size() - 1, static_cast<std::size_t>(p.satFraction * continuing.size()))];
            carriers = &g.bands.at(sat.systemChar());
            if (p.allBands) {
              for (std::size_t b = 0; b < carriers->size(); ++b) bandsHit.push_back(b);
            } else {
              bandsHit.push_back(std::min(carriers->size() - 1, static_cast<std::size_t>(p.bandFraction * carriers->size())));
            }
          }
          const long cycles = p.listed ? p.listedSlip.cycles : p.cycles;
          const bool flag = p.listed ? p.listedSlip.lli : p.lli;
          ArcState& arc = rx.arcs[sat];
          for (std::size_t b : bandsHit) {
            arc.ambiguity[b] += cycles;
            ambiguities_.push_back({tag, "rover", sat.toString(), (*carriers)[b], arc.ambiguity[b]});
            if (flag) lli[sat][b] = 1;
            slips_.push_back({tag, sat.toString(), (*carriers)[b], cycles, flag, "injected"});
            ++summary.injected;
          }
        }
      }

      // Observables.
      gnss::ObservationEpoch epoch;
      epoch.time = tag;
      for (auto& [sat, geo] : visible) {
        ArcState& arc = rx.arcs[sat];
        const char sys = sat.systemChar();
        const std::vector<std::string>& carriers = g.bands.at(sys);
        const double el = geo.azel.elevation;
        const double sinEl = std::max(std::sin(el), 0.1);
        const double ionoL1Base = ionosphere_.hasGpsKlobuchar
                                      ? gnss::klobucharDelay(ionosphere_.gpsAlpha, ionosphere_.gpsBeta, tag, llh, geo.azel)
                                      : 0.0;
        const double ionoL1 = ionoL1Base * (1.0 + (rx.rover ? g.iono_residual_per_km * baselineKm * ionoGain[sat] : 0.0));
        (rx.rover ? ionoAt[sat].first : ionoAt[sat].second) = ionoL1;
        const double tropo =
            gnss::saastamoinenDelay(llh, el) + ((rx.rover ? g.tropo_residual_m : 0.0) + rx.wetZenith) / sinEl;
        const double clockTerm = kSpeedOfLight * (clock - geo.state.clockBias);
        const double clockRate = kSpeedOfLight * (rx.clockDrift - geo.state.clockDrift);
        const double mpScale = std::exp(-el * constants::kRadToDeg / 20.0);
        // A multipath burst (rover only; no draws at all when the scenario has none).
        bool burst = false;
        if (rx.rover && burstStart > 0.0) {
          arc.burstCode.resize(carriers.size(), 0.0);
          arc.burstPhase.resize(carriers.size(), 0.0);
          if (arc.burstLeft <= 0.0 && u01(rx.burstRng) < burstStart) {
            arc.burstLeft = g.multipath_burst_s;
            std::fill(arc.burstCode.begin(), arc.burstCode.end(), 0.0);
            std::fill(arc.burstPhase.begin(), arc.burstPhase.end(), 0.0);
          }
          burst = arc.burstLeft > 0.0;
          arc.burstLeft -= dt;
        }
        gnss::SatelliteObservation obs;
        obs.sat = sat;
        for (std::size_t b = 0; b < carriers.size(); ++b) {
          const std::string& carrier = carriers[b];
          const double f = gnss::carrierFrequency(sat.system, carrier);
          const double lambda = kSpeedOfLight / f;
          const double iono = ionoL1 * (constants::kFreqL1 / f) * (constants::kFreqL1 / f);
          const double tgd = geo.eph ? gnss::groupDelay(*geo.eph, code('C', carrier)) : 0.0;
          arc.mpCode[b] = mpPhi * arc.mpCode[b] + mpDrive * n01(rx.rng);
          arc.mpPhase[b] = mpPhi * arc.mpPhase[b] + mpDrive * n01(rx.rng);
          double burstCodeM = 0.0, burstPhaseM = 0.0;
          if (burst) {
            arc.burstCode[b] = burstPhi * arc.burstCode[b] + burstDrive * n01(rx.burstRng);
            arc.burstPhase[b] = burstPhi * arc.burstPhase[b] + burstDrive * n01(rx.burstRng);
            burstCodeM = g.multipath_burst_code_m * arc.burstCode[b];
            burstPhaseM = g.multipath_burst_phase_m * arc.burstPhase[b];
          }
          const double pseudorange = geo.range + clockTerm + iono + tropo + kSpeedOfLight * tgd +
                                     g.multipath_code_m * mpScale * arc.mpCode[b] + burstCodeM + g.code_sigma_m / sinEl * n01(rx.rng);
          const double phaseMetres = geo.range + clockTerm - iono + tropo + g.multipath_phase_m * mpScale * arc.mpPhase[b] +
                                     burstPhaseM + g.phase_sigma_m / sinEl * n01(rx.rng);
          const double phase = phaseMetres / lambda + static_cast<double>(arc.ambiguity[b]) + rx.phaseOffset[sys][b];
          const double doppler = -(geo.rangeRate + clockRate) / lambda + g.doppler_sigma_hz / sinEl * n01(rx.rng);
          const double snr = 30.0 + 20.0 * std::sin(el) - 1.5 * static_cast<double>(b) + 0.3 * n01(rx.rng);
          const auto ssi = static_cast<std::uint8_t>(std::clamp(static_cast<int>(snr / 6.0), 1, 9));
          obs.values[code('C', carrier)] = {pseudorange, 0, ssi};
          obs.values[code('L', carrier)] = {phase, lli[sat][b], ssi};
          obs.values[code('D', carrier)] = {doppler, 0, ssi};
          obs.values[code('S', carrier)] = {snr, 0, 0};
        }
        epoch.satellites.push_back(obs);
        if (rx.rover) roverSeen[sat] = true;
      }
      (rx.rover ? roverWriter : baseWriter).write(epoch);
    }
    if (wetDelay) wetDelays_.push_back({tag, g.tropo_residual_m + receivers[0].wetZenith, receivers[1].wetZenith});
    for (const auto& [sat, iono] : ionoAt) ionosphereTruth_.push_back({tag, sat.toString(), iono.first, iono.second});
    ++summary.epochs;
  }
  if (progress) progress("gnss", epochCount, epochCount);
  roverWriter.close();
  baseWriter.close();
  summary.roverSatellites = roverSeen.size();
  return summary;
}

}  // namespace slipguard::sim
