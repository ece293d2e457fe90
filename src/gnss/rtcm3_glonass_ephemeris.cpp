// 1020 (RTCM 10403.3 table 3.5-23): DF038 slot, DF040 channel + 7, DF104-DF106, DF107 tk
// (5 bits hours, 6 bits minutes, 1 bit 30 s), DF108 Bn's MSB, DF109 P2, DF110 tb (15 min
// intervals), DF111-DF119 velocity / position / acceleration (sign-magnitude, 2^-20 km/s,
// 2^-11 km, 2^-30 km/s^2), DF120 P3, DF121 gamma_n (2^-40), DF122 P, DF123 ln, DF124 tau_n
// (2^-30 s), DF125 delta tau_n, DF126 E_n (days), DF127-DF136 (P4, FT, NT, M and the almanac
// time corrections, not kept), 7 reserved bits: 360 bits. tk and tb are Moscow time (UTC + 3 h).
#include "slipguard/gnss/rtcm3_ephemeris.h"

#include "rtcm3_bits.h"

#include <algorithm>
#include <cmath>

namespace slipguard::gnss {
namespace {

constexpr double kMoscowMinusUtc = 10800.0;
constexpr int kPayloadBits = 360;

// A UTC time held in a GpsTime (as its calendar fields), for day and week arithmetic in UTC.
GpsTime utcOf(const GpsTime& gpst) { return gpst - gpsMinusUtcSeconds(gpst); }

// The UTC time whose time of day (Moscow) is `moscowSeconds`, nearest `nearUtc`.
GpsTime nearestDay(double moscowSeconds, const GpsTime& nearUtc) {
  GpsTime t = nearUtc - nearUtc.secondsOfDay() + (moscowSeconds - kMoscowMinusUtc);
  if (t - nearUtc > 43200.0) t = t - 86400.0;
  if (t - nearUtc < -43200.0) t = t + 86400.0;
  return t;
}

}  // namespace

bool decodeRtcm3GlonassEphemeris(const std::vector<std::uint8_t>& payload, const GpsTime& approximate,
                                 GlonassEphemeris& g, std::string& problem) {
  detail::BitReader r(payload);
  g = GlonassEphemeris{};
  r.skip(12);                                         // DF002
  const int slot = static_cast<int>(r.u(6));          // DF038
  const int channel = static_cast<int>(r.u(5)) - 7;   // DF040
  r.skip(1 + 1 + 2);                                  // DF104-DF106
  const int hours = static_cast<int>(r.u(5));         // DF107
  const int minutes = static_cast<int>(r.u(6));
  const int halfMinutes = static_cast<int>(r.u(1));
  g.health = static_cast<double>(r.u(1));             // DF108
  r.skip(1);                                          // DF109
  const int tb = static_cast<int>(r.u(7));            // DF110
  for (int axis = 0; axis < 3; ++axis) {
    g.velocity[axis] = static_cast<double>(r.sm(24)) * std::ldexp(1.0, -20) * 1e3;     // DF111 / 114 / 117
    g.position[axis] = static_cast<double>(r.sm(27)) * std::ldexp(1.0, -11) * 1e3;     // DF112 / 115 / 118
    g.acceleration[axis] = static_cast<double>(r.sm(5)) * std::ldexp(1.0, -30) * 1e3;  // DF113 / 116 / 119
  }
  r.skip(1);                                                    // DF120
  g.gammaN = static_cast<double>(r.sm(11)) * std::ldexp(1.0, -40);  // DF121
  r.skip(2 + 1);                                                // DF122, DF123
  g.minusTauN = -static_cast<double>(r.sm(22)) * std::ldexp(1.0, -30);  // DF124
  r.skip(5);                                                    // DF125
  g.ageOfInformation = static_cast<double>(r.u(5));             // DF126
  for (int rest = kPayloadBits - static_cast<int>(r.position()); rest > 0; rest -= 32) r.skip(std::min(rest, 32));  // DF127-DF136, reserved
  if (r.overrun()) {
    problem = "1020 of " + std::to_string(payload.size()) + " bytes is too short (45 needed)";
    return false;
  }
  if (slot < 1 || slot > 24 || channel < -7 || channel > 13) {
    problem = "1020 for GLONASS slot " + std::to_string(slot) + " channel " + std::to_string(channel);
    return false;
  }
  if (tb > 95 || hours > 23 || minutes > 59) {
    problem = "1020 with an impossible time of day (tb " + std::to_string(tb) + ", tk " + std::to_string(hours) + ":" +
              std::to_string(minutes) + ")";
    return false;
  }
  g.sat = {GnssSystem::Glonass, slot};
  g.frequencyChannel = channel;
  // toe on the UTC day nearest the approximate time; tk within half a day of toe.
  const GpsTime toeUtc = nearestDay(tb * 900.0, utcOf(approximate));
  g.toe = toeUtc + gpsMinusUtcSeconds(approximate);
  const GpsTime frameUtc = nearestDay(hours * 3600.0 + minutes * 60.0 + halfMinutes * 30.0, toeUtc);
  g.messageFrameTime = frameUtc.secondsOfWeek();
  return true;
}

std::vector<std::uint8_t> encodeRtcm3GlonassEphemeris(const GlonassEphemeris& g, std::string* problem) {
  const auto fail = [&](const std::string& what) {
    if (problem) *problem = g.sat.toString() + ": " + what;
    return std::vector<std::uint8_t>{};
  };
  if (g.sat.prn < 1 || g.sat.prn > 24 || g.frequencyChannel < -7 || g.frequencyChannel > 13)
    return fail("slot or frequency channel outside 1020's range");
  const GpsTime toeUtc = utcOf(g.toe);
  const double toeMoscow = std::fmod(toeUtc.secondsOfDay() + kMoscowMinusUtc, 86400.0);
  const double tb = toeMoscow / 900.0;
  if (std::abs(tb - std::round(tb)) > 1e-6 || std::lround(tb) > 95)
    return fail("toe not a whole quarter hour of the Moscow day");
  // tk: seconds of the UTC week -> Moscow time of day, to 30 s.
  const double frameMoscow = std::fmod(std::fmod(g.messageFrameTime, 86400.0) + kMoscowMinusUtc + 86400.0, 86400.0);
  const long halfMinutes = std::lround(frameMoscow / 30.0) % 2880;
  detail::BitWriter w;
  // Each sign-magnitude value with its width, checked before anything is written.
  struct Scaled {
    double value;
    int bits;
  };
  std::vector<Scaled> values;
  for (int axis = 0; axis < 3; ++axis) {
    values.push_back({g.velocity[axis] / 1e3 / std::ldexp(1.0, -20), 24});
    values.push_back({g.position[axis] / 1e3 / std::ldexp(1.0, -11), 27});
    values.push_back({g.acceleration[axis] / 1e3 / std::ldexp(1.0, -30), 5});
  }
  values.push_back({g.gammaN / std::ldexp(1.0, -40), 11});
  values.push_back({-g.minusTauN / std::ldexp(1.0, -30), 22});
  for (const auto& v : values)
    if (!std::isfinite(v.value) || std::abs(std::round(v.value)) >= std::ldexp(1.0, v.bits - 1))
      return fail("a value outside its " + std::to_string(v.bits) + "-bit field");
  if (!(g.ageOfInformation >= 0.0 && g.ageOfInformation <= 31.0)) return fail("age of information outside 0-31 days");
  const auto sm = [&](const Scaled& v) { w.sm(std::llround(v.value), v.bits); };
  w.u(1020, 12);                                                  // DF002
  w.u(static_cast<std::uint64_t>(g.sat.prn), 6);                  // DF038
  w.u(static_cast<std::uint64_t>(g.frequencyChannel + 7), 5);     // DF040
  w.u(0, 1 + 1 + 2);                                              // DF104-DF106
  w.u(static_cast<std::uint64_t>(halfMinutes / 120), 5);          // DF107 hours
  w.u(static_cast<std::uint64_t>((halfMinutes / 2) % 60), 6);     //       minutes
  w.u(static_cast<std::uint64_t>(halfMinutes % 2), 1);            //       30 s
  w.u(g.health != 0.0 ? 1 : 0, 1);                                // DF108
  const auto tbIndex = static_cast<std::uint64_t>(std::lround(tb));
  w.u(tbIndex & 1u, 1);                                           // DF109 P2: tb odd
  w.u(tbIndex, 7);                                                // DF110
  for (std::size_t i = 0; i < 9; ++i) sm(values[i]);              // DF111-DF119
  w.u(0, 1);                                                      // DF120
  sm(values[9]);                                                  // DF121
  w.u(0, 2 + 1);                                                  // DF122, DF123
  sm(values[10]);                                                 // DF124
  w.sm(0, 5);                                                     // DF125
  w.u(static_cast<std::uint64_t>(std::lround(g.ageOfInformation)), 5);  // DF126
  w.u(0, 1 + 4 + 11 + 2 + 1 + 11);                                // DF127-DF132
  w.sm(0, 32);                                                    // DF133
  w.u(0, 5);                                                      // DF134
  w.sm(0, 22);                                                    // DF135
  w.u(0, 1 + 7);                                                  // DF136, reserved
  return w.bytes();
}

}  // namespace slipguard::gnss
