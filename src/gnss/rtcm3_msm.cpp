#include "slipguard/gnss/rtcm3_msm.h"

#include "rtcm3_bits.h"
#include "slipguard/core/constants.h"

#include <array>
#include <cmath>

namespace slipguard::gnss {
namespace {

constexpr double kRangeMs = constants::kSpeedOfLight * 1e-3;  // metres per millisecond of range

// Signal ID 1..32 -> RINEX 3 code suffix (RTCM 10403.3 tables 3.5-91 GPS, 3.5-96 GLONASS,
// 3.5-99 Galileo, 3.5-105 QZSS, 3.5-108 BeiDou as amended for B1C/B2a); "" reserved.
using SignalTable = std::array<const char*, 32>;
const SignalTable kGps = {"", "1C", "1P", "1W", "", "", "", "2C", "2P", "2W", "", "", "", "", "2S", "2L",
                          "2X", "", "", "", "", "5I", "5Q", "5X", "", "", "", "", "", "1S", "1L", "1X"};
const SignalTable kGlonass = {"", "1C", "1P", "", "", "", "", "2C", "2P", "", "", "", "", "", "", "",
                              "", "", "", "", "", "", "", "", "", "", "", "", "", "", "", ""};
const SignalTable kGalileo = {"", "1C", "1A", "1B", "1X", "1Z", "", "6C", "6A", "6B", "6X", "6Z", "", "7I", "7Q", "7X",
                              "", "8I", "8Q", "8X", "", "5I", "5Q", "5X", "", "", "", "", "", "", "", ""};
const SignalTable kQzss = {"", "1C", "", "", "", "", "", "", "6S", "6L", "6X", "", "", "", "2S", "2L",
                           "2X", "", "", "", "", "5I", "5Q", "5X", "", "", "", "", "", "1S", "1L", "1X"};
const SignalTable kBeidou = {"", "2I", "2Q", "2X", "", "", "", "6I", "6Q", "6X", "", "", "", "7I", "7Q", "7X",
                             "", "", "", "", "", "5D", "5P", "5X", "7D", "", "", "", "", "1D", "1P", "1X"};

const SignalTable* signalTable(GnssSystem system) {
  switch (system) {
    case GnssSystem::Gps: return &kGps;
    case GnssSystem::Glonass: return &kGlonass;
    case GnssSystem::Galileo: return &kGalileo;
    case GnssSystem::Qzss: return &kQzss;
    case GnssSystem::Beidou: return &kBeidou;
    default: return nullptr;
  }
}

// The satellite of mask bit `bit` (1..64): the PRN / slot itself; QZSS PRN 192 + bit is J<bit>.
SatId msmSatellite(GnssSystem system, int bit) { return {system, bit}; }

// t (GPST) moved by whole periods so it lies within half a period of `near`.
GpsTime nearest(GpsTime t, double period, const GpsTime& near) {
  const double d = t - near;
  return t - period * std::round(d / period);
}

}  // namespace

bool rtcm3MsmType(int messageNumber, GnssSystem& system, int& msmType) {
  const int base = messageNumber / 10 * 10;
  msmType = messageNumber - base;
  switch (base) {
    case 1070: system = GnssSystem::Gps; break;
    case 1080: system = GnssSystem::Glonass; break;
    case 1090: system = GnssSystem::Galileo; break;
    case 1110: system = GnssSystem::Qzss; break;
    case 1120: system = GnssSystem::Beidou; break;
    default: return false;
  }
  return msmType >= 4 && msmType <= 7;
}

std::string rtcm3MsmSignalCode(GnssSystem system, int signalId) {
  const SignalTable* t = signalTable(system);
  if (!t || signalId < 1 || signalId > 32) return "";
  return (*t)[static_cast<std::size_t>(signalId - 1)];
}

int rtcm3MsmSignalId(GnssSystem system, const std::string& suffix) {
  for (int id = 1; id <= 32; ++id)
    if (!suffix.empty() && rtcm3MsmSignalCode(system, id) == suffix) return id;
  return 0;
}

// DF402: indicator i > 0 stands for at least 2^(i+4) ms. DF407 (table 3.5-75): i ms below 64,
// then segments of 32 values whose step doubles: segment k = i / 32 - 1 starts at 2^(k+5) ms.
long long rtcm3LockTimeMs(int indicator, bool extended) {
  if (!extended) return indicator <= 0 ? 0 : (1LL << (indicator + 4));
  if (indicator < 64) return indicator;
  if (indicator > 704) return -1;
  const int k = indicator / 32 - 1;
  return (1LL << k) * (indicator - 32LL * (k + 1)) + (1LL << (k + 5));
}

GpsTime rtcm3MsmEpochTime(GnssSystem system, std::uint32_t field, const GpsTime& approximate) {
  const double week = GpsTime::kSecondsPerWeek, day = GpsTime::kSecondsPerDay;
  if (system == GnssSystem::Glonass) {
    // DF416 day of week (0 Sunday, 7 unknown), DF034 time of day in ms of GLONASS time (UTC + 3 h).
    const int dow = static_cast<int>(field >> 27);
    const double tod = (field & 0x7FFFFFFu) * 1e-3;
    const double leap = gpsMinusUtcSeconds(approximate);
    const GpsTime weekStart = GpsTime::fromWeekSow(approximate.week(), 0.0);
    if (dow == 7) {
      const GpsTime dayStart = approximate - approximate.secondsOfDay();
      return nearest(dayStart + (tod - 10800.0 + leap), day, approximate);
    }
    return nearest(weekStart + (dow * day + tod - 10800.0 + leap), week, approximate);
  }
  double sow = field * 1e-3;  // DF004 / DF248 / DF428 / DF427, ms of week
  if (system == GnssSystem::Beidou) sow += kGpsMinusBdtSeconds;
  return nearest(GpsTime::fromWeekSow(approximate.week(), sow), week, approximate);
}

bool Rtcm3MsmDecoder::decode(const std::vector<std::uint8_t>& payload, const GpsTime& approximate,
                             Rtcm3MsmMessage& out, std::string& problem) {
  detail::BitReader r(payload);
  const int number = static_cast<int>(r.u(12));  // DF002
  GnssSystem system;
  int type = 0;
  if (!rtcm3MsmType(number, system, type)) {
    problem = "message " + std::to_string(number) + " is not an MSM4-7";
    return false;
  }
  out = Rtcm3MsmMessage{};
  out.system = system;
  out.msmType = type;
  // MSM header (table 3.5-78).
  out.station = static_cast<int>(r.u(12));                           // DF003
  const auto epochField = static_cast<std::uint32_t>(r.u(30));        // DF004 / DF416+DF034 / ...
  out.moreFollow = r.u(1);                                            // DF393
  r.skip(3 + 7 + 2 + 2 + 1 + 3);  // DF409 IODS, DF001 reserved, DF411, DF412, DF417, DF418
  const std::uint64_t satMask = r.u(64);                              // DF394
  const auto sigMask = static_cast<std::uint32_t>(r.u(32));           // DF395
  std::vector<int> sats, sigs;
  for (int i = 0; i < 64; ++i)
    if ((satMask >> (63 - i)) & 1u) sats.push_back(i + 1);
  for (int i = 0; i < 32; ++i)
    if ((sigMask >> (31 - i)) & 1u) sigs.push_back(i + 1);
  const std::size_t nSat = sats.size(), nSig = sigs.size();
  if (nSat * nSig > 64) {
    problem = "MSM " + std::to_string(number) + " with " + std::to_string(nSat) + " satellites x " +
              std::to_string(nSig) + " signals (the cell mask holds at most 64)";
    return false;
  }
  std::vector<std::pair<std::size_t, std::size_t>> cells;  // (satellite index, signal index)
  for (std::size_t i = 0; i < nSat; ++i)
    for (std::size_t j = 0; j < nSig; ++j)
      if (r.u(1)) cells.emplace_back(i, j);                          // DF396
  if (r.overrun()) {
    problem = "MSM " + std::to_string(number) + " truncated in its header";
    return false;
  }
  out.time = rtcm3MsmEpochTime(system, epochField, approximate);

  // Satellite data (table 3.5-79 / 3.5-80), field by field over all satellites.
  const bool withRates = type == 5 || type == 7;
  std::vector<double> roughMs(nSat, 0.0), roughRate(nSat, 0.0);
  std::vector<bool> roughValid(nSat, true), rateValid(nSat, withRates);
  std::vector<int> extended(nSat, 15);
  for (std::size_t i = 0; i < nSat; ++i) {
    const auto ms = r.u(8);  // DF397, 255: not available
    roughValid[i] = ms != 255;
    roughMs[i] = static_cast<double>(ms);
  }
  if (withRates)
    for (std::size_t i = 0; i < nSat; ++i) extended[i] = static_cast<int>(r.u(4));  // extended info
  for (std::size_t i = 0; i < nSat; ++i) roughMs[i] += r.u(10) / 1024.0;          // DF398
  if (withRates)
    for (std::size_t i = 0; i < nSat; ++i) {
      const auto rate = r.s(14);  // DF399, m/s; -8192: not available
      rateValid[i] = rate != -8192;
      roughRate[i] = static_cast<double>(rate);
    }

  // Signal data (table 3.5-81 ...): field by field over all cells.
  const bool high = type >= 6;
  const std::size_t nCell = cells.size();
  std::vector<double> finePr(nCell), finePh(nCell), fineRate(nCell, 0.0), cnr(nCell);
  std::vector<bool> prValid(nCell), phValid(nCell), fineRateValid(nCell, withRates), half(nCell);
  std::vector<long long> lock(nCell);
  for (std::size_t c = 0; c < nCell; ++c) {
    const auto v = high ? r.s(20) : r.s(15);  // DF405 2^-29 ms / DF400 2^-24 ms
    prValid[c] = v != (high ? -(1 << 19) : -(1 << 14));
    finePr[c] = static_cast<double>(v) * (high ? std::ldexp(1.0, -29) : std::ldexp(1.0, -24));
  }
  for (std::size_t c = 0; c < nCell; ++c) {
    const auto v = high ? r.s(24) : r.s(22);  // DF406 2^-31 ms / DF401 2^-29 ms
    phValid[c] = v != (high ? -(1 << 23) : -(1 << 21));
    finePh[c] = static_cast<double>(v) * (high ? std::ldexp(1.0, -31) : std::ldexp(1.0, -29));
  }
  for (std::size_t c = 0; c < nCell; ++c) lock[c] = rtcm3LockTimeMs(static_cast<int>(r.u(high ? 10 : 4)), high);
  for (std::size_t c = 0; c < nCell; ++c) half[c] = r.u(1);  // DF420
  for (std::size_t c = 0; c < nCell; ++c)
    cnr[c] = high ? r.u(10) / 16.0 : static_cast<double>(r.u(6));  // DF408 / DF403
  if (withRates)
    for (std::size_t c = 0; c < nCell; ++c) {
      const auto v = r.s(15);  // DF404, 0.0001 m/s; -16384: not available
      fineRateValid[c] = v != -16384;
      fineRate[c] = static_cast<double>(v) * 1e-4;
    }
  if (r.overrun()) {
    problem = "MSM " + std::to_string(number) + " truncated: " + std::to_string(payload.size()) + " bytes for " +
              std::to_string(nSat) + " satellites and " + std::to_string(nCell) + " signals";
    return false;
  }

  // GLONASS channels from the extended satellite information (DF419 for GLONASS: channel + 7).
  if (system == GnssSystem::Glonass && withRates)
    for (std::size_t i = 0; i < nSat; ++i)
      if (extended[i] <= 13) glonassChannels_[sats[i]] = extended[i] - 7;

  for (std::size_t c = 0; c < nCell; ++c) {
    const auto [i, j] = cells[c];
    const std::string suffix = rtcm3MsmSignalCode(system, sigs[j]);
    if (suffix.empty()) {
      ++unmapped_;
      continue;
    }
    const SatId sat = msmSatellite(system, sats[i]);
    int channel = 0;
    bool haveWavelength = true;
    if (system == GnssSystem::Glonass) {
      const auto it = glonassChannels_.find(sat.prn);
      haveWavelength = it != glonassChannels_.end();
      if (haveWavelength) channel = it->second;
    }
    const double wavelength = haveWavelength ? carrierWavelength(system, "L" + suffix, channel) : 0.0;
    if (out.satellites.empty() || out.satellites.back().sat != sat) out.satellites.push_back({sat, {}});
    auto& values = out.satellites.back().values;
    if (roughValid[i] && prValid[c]) values["C" + suffix].value = (roughMs[i] + finePr[c]) * kRangeMs;
    // LLI from the lock time (see the header comment); kept per signal whether or not the
    // carrier is valid, so a slip while the phase is missing shows on the next one.
    const auto [it, firstSeen] = locks_.try_emplace(std::make_pair(sat, suffix));
    LockState& state = it->second;
    state.slipPending = state.slipPending || firstSeen || lock[c] <= 0 || lock[c] < state.lockMs;
    state.lockMs = lock[c];
    if (roughValid[i] && phValid[c]) {
      if (wavelength > 0.0) {
        ObservationValue& v = values["L" + suffix];
        v.value = (roughMs[i] + finePh[c]) * kRangeMs / wavelength;
        v.lli = static_cast<std::uint8_t>((state.slipPending ? 1 : 0) | (half[c] ? 2 : 0));
        state.slipPending = false;
      } else {
        ++noChannel_;
      }
    }
    if (rateValid[i] && fineRateValid[c]) {
      if (wavelength > 0.0) values["D" + suffix].value = -(roughRate[i] + fineRate[c]) / wavelength;
      else ++noChannel_;
    }
    if (cnr[c] > 0.0) values["S" + suffix].value = cnr[c];
    if (values.empty()) out.satellites.pop_back();
  }
  return true;
}

}  // namespace slipguard::gnss
