#include "slipguard/gnss/rtcm3_encoder.h"

#include "rtcm3_bits.h"
#include "slipguard/core/constants.h"
#include "slipguard/gnss/rtcm3_msm.h"

#include <algorithm>
#include <cmath>

namespace slipguard::gnss {
namespace {

constexpr double kRangeMs = constants::kSpeedOfLight * 1e-3;

int msmBase(GnssSystem s) {
  switch (s) {
    case GnssSystem::Gps: return 1070;
    case GnssSystem::Glonass: return 1080;
    case GnssSystem::Galileo: return 1090;
    case GnssSystem::Qzss: return 1110;
    case GnssSystem::Beidou: return 1120;
    default: return 0;
  }
}

// The 30-bit epoch time field of `system` (the inverse of rtcm3MsmEpochTime).
std::uint32_t epochField(GnssSystem system, const GpsTime& t) {
  if (system == GnssSystem::Glonass) {
    const GpsTime moscow = t - gpsMinusUtcSeconds(t) + 10800.0;
    const double sow = moscow.secondsOfWeek();
    const auto dow = static_cast<std::uint32_t>(sow / 86400.0);
    const auto tod = static_cast<std::uint32_t>(std::llround((sow - dow * 86400.0) * 1e3)) % 86400000u;
    return (dow << 27) | tod;
  }
  const GpsTime s = system == GnssSystem::Beidou ? t - kGpsMinusBdtSeconds : t;
  return static_cast<std::uint32_t>(std::llround(s.secondsOfWeek() * 1e3)) % 604800000u;
}

std::int64_t roundTo(double v, double unit) { return std::llround(v / unit); }

}  // namespace

int rtcm3LockTimeIndicator(double lockSeconds) {
  const auto ms = static_cast<long long>(std::floor(lockSeconds * 1e3));
  int best = 0;
  for (int i = 0; i <= 704; ++i)
    if (rtcm3LockTimeMs(i, true) <= ms) best = i;
  return best;
}

std::vector<std::vector<std::uint8_t>> Rtcm3MsmEncoder::encode(const ObservationEpoch& epoch) {
  std::vector<std::vector<std::uint8_t>> out;
  struct Group {
    GnssSystem system;
    std::vector<const SatelliteObservation*> sats;
    std::vector<int> signals;
  };
  std::vector<Group> groups;
  for (GnssSystem system : {GnssSystem::Gps, GnssSystem::Glonass, GnssSystem::Galileo, GnssSystem::Qzss,
                            GnssSystem::Beidou}) {
    std::vector<const SatelliteObservation*> sats;
    std::vector<int> signals;
    for (const auto& s : epoch.satellites) {
      if (s.sat.system != system || s.sat.prn < 1 || s.sat.prn > 64) continue;
      bool any = false;
      for (const auto& [code, v] : s.values) {
        if (!v.valid()) continue;
        const int id = rtcm3MsmSignalId(system, code.substr(1));
        if (id == 0) {
          ++dropped_;
          continue;
        }
        any = true;
        if (std::find(signals.begin(), signals.end(), id) == signals.end()) signals.push_back(id);
      }
      if (any) sats.push_back(&s);
    }
    if (sats.empty()) continue;
    std::sort(signals.begin(), signals.end());
    std::sort(sats.begin(), sats.end(), [](auto* a, auto* b) { return a->sat.prn < b->sat.prn; });
    // At most 64 cells (DF396): satellites in groups of 64 / signals.
    const std::size_t perGroup = std::max<std::size_t>(1, 64 / signals.size());
    for (std::size_t i = 0; i < sats.size(); i += perGroup)
      groups.push_back({system, std::vector<const SatelliteObservation*>(
                                    sats.begin() + static_cast<std::ptrdiff_t>(i),
                                    sats.begin() + static_cast<std::ptrdiff_t>(std::min(sats.size(), i + perGroup))),
                        signals});
  }
  for (std::size_t g = 0; g < groups.size(); ++g)
    out.push_back(encodeGroup(epoch, groups[g].system, groups[g].sats, groups[g].signals, g + 1 < groups.size()));
  return out;
}

std::vector<std::uint8_t> Rtcm3MsmEncoder::encodeGroup(const ObservationEpoch& epoch, GnssSystem system,
                                                       const std::vector<const SatelliteObservation*>& sats,
                                                       const std::vector<int>& signalIds, bool moreFollow) {
  detail::BitWriter w;
  // Header (table 3.5-78).
  w.u(static_cast<std::uint64_t>(msmBase(system) + 7), 12);  // DF002
  w.u(static_cast<std::uint64_t>(station_), 12);             // DF003
  w.u(epochField(system, epoch.time), 30);                   // DF004 / DF416+DF034 / DF248 / DF427 / DF428
  w.u(moreFollow ? 1 : 0, 1);                                // DF393
  w.u(0, 3 + 7 + 2 + 2 + 1 + 3);                             // DF409, DF001, DF411, DF412, DF417, DF418
  std::uint64_t satMask = 0;
  for (const auto* s : sats) satMask |= 1ull << (64 - s->sat.prn);
  w.u(satMask, 64);  // DF394
  std::uint32_t sigMask = 0;
  for (int id : signalIds) sigMask |= 1u << (32 - id);
  w.u(sigMask, 32);  // DF395

  // Per satellite: the rough range (ms, to 2^-10) from its first pseudorange; the wavelength of
  // each cell.
  const std::size_t nSat = sats.size(), nSig = signalIds.size();
  std::vector<double> rough(nSat, 0.0), rate(nSat, 0.0);
  std::vector<bool> roughOk(nSat, false), rateOk(nSat, false);
  std::vector<int> info(nSat, 0);
  std::vector<std::vector<double>> rates(nSat);
  struct Cell {
    std::size_t sat;
    std::string suffix;
    double wavelength;
  };
  std::vector<Cell> cells;
  for (std::size_t i = 0; i < nSat; ++i) {
    const auto& s = *sats[i];
    int channel = 0;
    bool haveChannel = true;
    if (system == GnssSystem::Glonass) {
      const auto it = glonassChannels_.find(s.sat.prn);
      haveChannel = it != glonassChannels_.end();
      if (haveChannel) channel = it->second;
      info[i] = haveChannel ? channel + 7 : 15;
    }
    for (std::size_t j = 0; j < nSig; ++j) {
      const std::string suffix = rtcm3MsmSignalCode(system, signalIds[j]);
      bool present = false;
      for (const char kind : {'C', 'L', 'D', 'S'})
        if (s.find(std::string(1, kind) + suffix)) present = true;
      w.u(present ? 1 : 0, 1);  // DF396
      if (!present) continue;
      const double wavelength = haveChannel ? carrierWavelength(system, "L" + suffix, channel) : 0.0;
      cells.push_back({i, suffix, wavelength});
      const ObservationValue* c = s.find("C" + suffix);
      if (!roughOk[i] && c && c->value > 0.0 && c->value < 255.0 * kRangeMs) {
        rough[i] = std::ldexp(std::round(std::ldexp(c->value / kRangeMs, 10)), -10);
        roughOk[i] = true;
      }
      if (const ObservationValue* d = s.find("D" + suffix); d && wavelength > 0.0) rates[i].push_back(-d->value * wavelength);
    }
  }
  // The rough rate (DF399, whole m/s) midway between the satellite's signals, so each fine
  // rate (DF404, +-1.6383 m/s) has the most room.
  for (std::size_t i = 0; i < nSat; ++i) {
    if (rates[i].empty()) continue;
    const auto [lo, hi] = std::minmax_element(rates[i].begin(), rates[i].end());
    const double r = std::round(0.5 * (*lo + *hi));
    if (std::abs(r) < 8191.0) rate[i] = r, rateOk[i] = true;
  }
  // Satellite data (table 3.5-80): DF397, extended info, DF398, DF399.
  for (std::size_t i = 0; i < nSat; ++i) w.u(roughOk[i] ? static_cast<std::uint64_t>(std::floor(rough[i])) : 255, 8);
  for (std::size_t i = 0; i < nSat; ++i) w.u(static_cast<std::uint64_t>(info[i]), 4);
  for (std::size_t i = 0; i < nSat; ++i)
    w.u(roughOk[i] ? static_cast<std::uint64_t>(std::llround(std::ldexp(rough[i] - std::floor(rough[i]), 10))) : 0, 10);
  for (std::size_t i = 0; i < nSat; ++i) w.s(rateOk[i] ? static_cast<std::int64_t>(rate[i]) : -8192, 14);

  // Signal data (table 3.5-82), field by field over the cells.
  const std::size_t n = cells.size();
  std::vector<std::int64_t> pr(n, -(1 << 19)), ph(n, -(1 << 23)), rr(n, -16384), cnr(n, 0), lock(n, 0);
  std::vector<int> half(n, 0);
  for (std::size_t c = 0; c < n; ++c) {
    const auto& cell = cells[c];
    const auto& s = *sats[cell.sat];
    const double roughM = rough[cell.sat] * kRangeMs;
    if (const ObservationValue* v = s.find("C" + cell.suffix); v && roughOk[cell.sat]) {
      const std::int64_t f = roundTo((v->value - roughM) / kRangeMs, std::ldexp(1.0, -29));
      if (std::abs(f) < (1 << 19)) pr[c] = f;
      else ++dropped_;
    }
    Arc& arc = arcs_[{s.sat, cell.suffix}];
    if (const ObservationValue* v = s.find("L" + cell.suffix); v && roughOk[cell.sat] && cell.wavelength > 0.0) {
      const double window = std::ldexp(1.0, -8) * kRangeMs - 1.0;  // DF406's range, less a metre
      bool newArc = !arc.open || (v->lli & 1);
      double phaseM = (v->value - arc.offsetCycles) * cell.wavelength - roughM;
      if (!newArc && std::abs(phaseM) > window) newArc = true;
      if (newArc) {
        arc.offsetCycles = std::round(v->value - roughM / cell.wavelength);
        arc.start = epoch.time;
        arc.open = true;
        phaseM = (v->value - arc.offsetCycles) * cell.wavelength - roughM;
      }
      const std::int64_t f = roundTo(phaseM / kRangeMs, std::ldexp(1.0, -31));
      if (std::abs(f) < (1 << 23)) ph[c] = f;
      else ++dropped_;
      half[c] = (v->lli & 2) ? 1 : 0;
      lock[c] = rtcm3LockTimeIndicator(epoch.time - arc.start);
    } else if (v) {
      ++dropped_;
    }
    // A cell without a carrier this epoch keeps its arc's lock time: a missing phase is no slip.
    if (!s.find("L" + cell.suffix) && arc.open) lock[c] = rtcm3LockTimeIndicator(epoch.time - arc.start);
    if (const ObservationValue* v = s.find("D" + cell.suffix); v && rateOk[cell.sat] && cell.wavelength > 0.0) {
      const std::int64_t f = roundTo(-v->value * cell.wavelength - rate[cell.sat], 1e-4);
      if (std::abs(f) < 16384) rr[c] = f;
      else ++dropped_;
    } else if (v) {
      ++dropped_;
    }
    if (const ObservationValue* v = s.find("S" + cell.suffix))
      cnr[c] = std::clamp<std::int64_t>(roundTo(v->value, 1.0 / 16.0), 0, 1023);
  }
  for (auto v : pr) w.s(v, 20);                       // DF405
  for (auto v : ph) w.s(v, 24);                       // DF406
  for (auto v : lock) w.u(static_cast<std::uint64_t>(v), 10);  // DF407
  for (auto v : half) w.u(static_cast<std::uint64_t>(v), 1);   // DF420
  for (auto v : cnr) w.u(static_cast<std::uint64_t>(v), 10);   // DF408
  for (auto v : rr) w.s(v, 15);                       // DF404
  return w.bytes();
}

std::vector<std::uint8_t> encodeRtcm3BasePosition(const Rtcm3BasePosition& base, bool withHeight) {
  detail::BitWriter w;
  w.u(withHeight ? 1006 : 1005, 12);                       // DF002
  w.u(static_cast<std::uint64_t>(base.station), 12);       // DF003
  w.u(0, 6);                                               // DF021 ITRF realisation year
  w.u(1, 1), w.u(1, 1), w.u(1, 1), w.u(0, 1);              // DF022-DF024, DF141
  w.s(roundTo(base.ecef.x(), 1e-4), 38);                   // DF025
  w.u(0, 1), w.u(0, 1);                                    // DF142, DF001
  w.s(roundTo(base.ecef.y(), 1e-4), 38);                   // DF026
  w.u(0, 2);                                               // DF364
  w.s(roundTo(base.ecef.z(), 1e-4), 38);                   // DF027
  if (withHeight) w.u(static_cast<std::uint64_t>(std::max<std::int64_t>(0, roundTo(base.antennaHeight, 1e-4))), 16);  // DF028
  return w.bytes();
}

}  // namespace slipguard::gnss
