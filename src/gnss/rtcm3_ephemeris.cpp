#include "slipguard/gnss/rtcm3_ephemeris.h"

#include "rtcm3_bits.h"
#include "slipguard/gnss/galileo_inav.h"
#include "slipguard/gnss/gps_lnav.h"

#include <cmath>

namespace slipguard::gnss {
namespace {

constexpr double kSemicircle = 3.1415926535898;  // IS-GPS-200's value of pi for semicircles

// One data field of a Kepler ephemeris message, in transmission order. `Value` fields map
// linearly to a member (member = raw * lsb * unit); the others need the message's context.
enum class Slot { Value, Prn, Week, Toc, Ura, Sisa, FitFlag, HealthBits, Spare };
struct Field {
  Slot slot;
  int bits;
  bool isSigned = false;
  double lsb = 1.0;
  double KeplerEphemeris::*member = nullptr;
  double unit = 1.0;  // kSemicircle for angles broadcast in semicircles
  int shift = 0;      // HealthBits: position in RINEX's health word
};

Field u(double KeplerEphemeris::*m, int bits, double lsb = 1.0) { return {Slot::Value, bits, false, lsb, m}; }
Field s(double KeplerEphemeris::*m, int bits, int exponent) { return {Slot::Value, bits, true, std::ldexp(1.0, exponent), m}; }
Field angle(double KeplerEphemeris::*m, int bits, int exponent) {
  return {Slot::Value, bits, true, std::ldexp(1.0, exponent), m, kSemicircle};
}
Field special(Slot slot, int bits, double lsb = 1.0) { return {slot, bits, false, lsb}; }
Field health(int bits, int shift) { return {Slot::HealthBits, bits, false, 1.0, nullptr, 1.0, shift}; }

using E = KeplerEphemeris;

// The orbit fields from Crs to OMEGADOT, common to every message but for the widths of the
// harmonic terms (16 bits at 2^-5 / 2^-29, BeiDou 18 bits at 2^-6 / 2^-31) and toe's unit.
std::vector<Field> orbit(int harmonicBits, int radialExp, int angularExp, int toeBits, double toeLsb) {
  return {s(&E::crs, harmonicBits, radialExp), angle(&E::deltaN, 16, -43), angle(&E::m0, 32, -31),
          s(&E::cuc, harmonicBits, angularExp), u(&E::e, 32, std::ldexp(1.0, -33)), s(&E::cus, harmonicBits, angularExp),
          u(&E::sqrtA, 32, std::ldexp(1.0, -19)), u(&E::toeSeconds, toeBits, toeLsb), s(&E::cic, harmonicBits, angularExp),
          angle(&E::omega0, 32, -31), s(&E::cis, harmonicBits, angularExp), angle(&E::i0, 32, -31),
          s(&E::crc, harmonicBits, radialExp), angle(&E::omega, 32, -31), angle(&E::omegaDot, 24, -43)};
}

std::vector<Field> join(std::vector<Field> a, const std::vector<Field>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct MessageLayout {
  int number;
  GnssSystem system;
  int maxPrn;
  int weekModulus;
  std::vector<Field> fields;  // after DF002
};

const std::vector<MessageLayout>& layouts() {
  static const std::vector<MessageLayout> all = [] {
    std::vector<MessageLayout> v;
    // 1019 (table 3.5-21).
    v.push_back({1019, GnssSystem::Gps, 32, 1024,
                 join(join({special(Slot::Prn, 6), special(Slot::Week, 10), special(Slot::Ura, 4), u(&E::codesOnL2, 2),
                            angle(&E::idot, 14, -43), u(&E::iode, 8), special(Slot::Toc, 16, 16.0), s(&E::af2, 8, -55),
                            s(&E::af1, 16, -43), s(&E::af0, 22, -31), u(&E::iodc, 10)},
                           orbit(16, -5, -29, 16, 16.0)),
                      {s(&E::tgd1, 8, -31), u(&E::health, 6), u(&E::l2pFlag, 1), special(Slot::FitFlag, 1)})});
    // 1042 (DF488-DF515).
    v.push_back({1042, GnssSystem::Beidou, 63, 8192,
                 join(join({special(Slot::Prn, 6), special(Slot::Week, 13), special(Slot::Ura, 4), angle(&E::idot, 14, -43),
                            u(&E::iode, 5), special(Slot::Toc, 17, 8.0), s(&E::af2, 11, -66), s(&E::af1, 22, -50),
                            s(&E::af0, 24, -33), u(&E::iodc, 5)},
                           orbit(18, -6, -31, 17, 8.0)),
                      {{Slot::Value, 10, true, 1e-10, &E::tgd1}, {Slot::Value, 10, true, 1e-10, &E::tgd2}, u(&E::health, 1)})});
    // 1044 (DF429-DF457).
    v.push_back({1044, GnssSystem::Qzss, 10, 1024,
                 join(join({special(Slot::Prn, 4), special(Slot::Toc, 16, 16.0), s(&E::af2, 8, -55), s(&E::af1, 16, -43),
                            s(&E::af0, 22, -31), u(&E::iode, 8)},
                           orbit(16, -5, -29, 16, 16.0)),
                      {angle(&E::idot, 14, -43), u(&E::codesOnL2, 2), special(Slot::Week, 10), special(Slot::Ura, 4),
                       u(&E::health, 6), s(&E::tgd1, 8, -31), u(&E::iodc, 10), special(Slot::FitFlag, 1)})});
    // 1045 / 1046 (DF252, DF286-DF317): the same up to BGD E5a/E1, then the health of the
    // message's signals (E5a; E5b and E1-B) into RINEX's health bits.
    const std::vector<Field> galileo =
        join(join({special(Slot::Prn, 6), special(Slot::Week, 12), u(&E::iode, 10), special(Slot::Sisa, 8),
                   angle(&E::idot, 14, -43), special(Slot::Toc, 14, 60.0), s(&E::af2, 6, -59), s(&E::af1, 21, -46),
                   s(&E::af0, 31, -34)},
                  orbit(16, -5, -29, 14, 60.0)),
             {s(&E::tgd1, 10, -32)});
    v.push_back({1045, GnssSystem::Galileo, 63, 4096,
                 join(galileo, {health(2, 4), health(1, 3), special(Slot::Spare, 7)})});
    v.push_back({1046, GnssSystem::Galileo, 63, 4096,
                 join(galileo, {s(&E::tgd2, 10, -32), health(2, 7), health(1, 6), health(2, 1), health(1, 0),
                                special(Slot::Spare, 2)})});
    return v;
  }();
  return all;
}

const MessageLayout* layoutOf(int number) {
  for (const auto& l : layouts())
    if (l.number == number) return &l;
  return nullptr;
}

std::size_t payloadBytes(const MessageLayout& l) {
  std::size_t bits = 12;
  for (const auto& f : l.fields) bits += static_cast<std::size_t>(f.bits);
  return (bits + 7) / 8;
}

constexpr int kGalileoWeekOffset = 1024;  // RINEX's Galileo week (GPS-aligned) = GST week + 1024

int uraIndex(double metres) {
  for (int i = 0; i < 15; ++i)
    if (gpsUraMetres(i) >= metres - 1e-9) return i;
  return 15;
}

int sisaIndex(double metres) {
  if (metres < 0.0) return 255;  // no accuracy prediction
  for (int i = 0; i <= 125; ++i)
    if (galileoSisaMetres(i) >= metres - 1e-9) return i;
  return 255;
}

// The week and seconds in the message's own time scale (BDT for BeiDou) and what maps them to GPST.
struct Scale {
  int weekOffset = 0;
  double toGpst = 0.0;
};
Scale scaleOf(GnssSystem system) {
  return system == GnssSystem::Beidou ? Scale{kBdtWeekOffset, kGpsMinusBdtSeconds} : Scale{};
}

}  // namespace

bool isRtcm3KeplerEphemeris(int messageNumber) { return layoutOf(messageNumber) != nullptr; }

bool decodeRtcm3KeplerEphemeris(const std::vector<std::uint8_t>& payload, const GpsTime& approximate, KeplerEphemeris& e,
                                std::string& problem) {
  detail::BitReader r(payload);
  const int number = static_cast<int>(r.u(12));
  const MessageLayout* layout = layoutOf(number);
  if (!layout) {
    problem = "message " + std::to_string(number) + " is no Kepler ephemeris";
    return false;
  }
  e = KeplerEphemeris{};
  int prn = 0, truncatedWeek = 0, fitFlag = 0;
  double tocSeconds = 0.0;
  for (const Field& f : layout->fields) {
    const std::int64_t raw = f.isSigned ? r.s(f.bits) : static_cast<std::int64_t>(r.u(f.bits));
    switch (f.slot) {
      case Slot::Value: e.*f.member = static_cast<double>(raw) * f.lsb * f.unit; break;
      case Slot::Prn: prn = static_cast<int>(raw); break;
      case Slot::Week: truncatedWeek = static_cast<int>(raw); break;
      case Slot::Toc: tocSeconds = static_cast<double>(raw) * f.lsb; break;
      case Slot::Ura: e.accuracy = gpsUraMetres(static_cast<int>(raw)); break;
      case Slot::Sisa: e.accuracy = galileoSisaMetres(static_cast<int>(raw)); break;
      case Slot::FitFlag: fitFlag = static_cast<int>(raw); break;
      case Slot::HealthBits: e.health += static_cast<double>(raw << f.shift); break;
      case Slot::Spare: break;
    }
  }
  if (r.overrun()) {
    problem = std::to_string(number) + " of " + std::to_string(payload.size()) + " bytes is too short (" +
              std::to_string(payloadBytes(*layout)) + " needed)";
    return false;
  }
  if (prn < 1 || prn > layout->maxPrn) {
    problem = std::to_string(number) + " for " + std::string(1, static_cast<char>(layout->system)) + " satellite " +
              std::to_string(prn);
    return false;
  }
  if (e.toeSeconds >= 604800.0 || tocSeconds >= 604800.0) {
    problem = std::to_string(number) + " with toe / toc beyond the week (" + std::to_string(e.toeSeconds) + " / " +
              std::to_string(tocSeconds) + " s)";
    return false;
  }
  e.sat = {layout->system, prn};
  const Scale scale = scaleOf(layout->system);
  const GpsTime approxOwn = approximate - scale.toGpst;
  int week = 0;
  switch (layout->system) {
    case GnssSystem::Gps:
      // Fit interval (IS-GPS-200 20.3.4.4): flag 0 -> 4 h; 1 -> more than 4 h, by IODC.
      e.fitInterval = gpsFitIntervalHours(fitFlag, static_cast<int>(e.iodc));
      week = resolveWeekRollover(truncatedWeek, 1024, approximate);
      break;
    case GnssSystem::Qzss:
      e.fitInterval = fitFlag;
      week = resolveWeekRollover(truncatedWeek, 1024, approximate);
      break;
    case GnssSystem::Galileo:
      e.galileoNav = number == 1045 ? GalileoNavType::FNav : GalileoNavType::INav;
      e.codesOnL2 = number == 1045 ? 258 : 517;
      week = resolveWeekRollover((truncatedWeek + kGalileoWeekOffset) % 4096, 4096, approximate);
      break;
    default: {  // BeiDou: the BDT week nearest the approximate time
      const int nearWeek = approxOwn.week() - kBdtWeekOffset;
      week = truncatedWeek + 8192 * static_cast<int>(std::lround((nearWeek - truncatedWeek) / 8192.0));
    }
  }
  // Then toe's week where toe lies across a week boundary from the approximate time.
  setBroadcastTimes(e, week, approxOwn - GpsTime::fromWeekSow(week + scale.weekOffset, 0.0), tocSeconds,
                    scale.weekOffset, scale.toGpst);
  return true;
}

std::vector<std::uint8_t> encodeRtcm3KeplerEphemeris(const KeplerEphemeris& e, std::string* problem) {
  const auto fail = [&](const std::string& what) {
    if (problem) *problem = e.sat.toString() + ": " + what;
    return std::vector<std::uint8_t>{};
  };
  int number = 0;
  switch (e.sat.system) {
    case GnssSystem::Gps: number = 1019; break;
    case GnssSystem::Beidou: number = 1042; break;
    case GnssSystem::Qzss: number = 1044; break;
    case GnssSystem::Galileo:
      if (e.galileoNav == GalileoNavType::None) return fail("Galileo record of neither I/NAV nor F/NAV");
      number = e.galileoNav == GalileoNavType::FNav ? 1045 : 1046;
      break;
    default: return fail("no RTCM 3 Kepler ephemeris message for this system");
  }
  const MessageLayout& layout = *layoutOf(number);
  const Scale scale = scaleOf(e.sat.system);
  if (e.sat.prn < 1 || e.sat.prn > layout.maxPrn) return fail("satellite number out of the message's range");
  const int week = static_cast<int>(e.week);
  const double tocSeconds =
      std::fmod((e.toc - scale.toGpst) - GpsTime::fromWeekSow(week + scale.weekOffset, 0.0) + 6048000.0, 604800.0);
  detail::BitWriter w;
  w.u(static_cast<std::uint64_t>(number), 12);
  for (const Field& f : layout.fields) {
    std::int64_t raw = 0;
    switch (f.slot) {
      case Slot::Value:
        if (!std::isfinite(e.*f.member) || std::abs(e.*f.member / f.unit / f.lsb) > 1e18) return fail("a value not finite");
        raw = std::llround(e.*f.member / f.unit / f.lsb);
        break;
      case Slot::Prn: raw = e.sat.prn; break;
      case Slot::Week:
        raw = e.sat.system == GnssSystem::Galileo ? week - kGalileoWeekOffset : week;
        raw = ((raw % layout.weekModulus) + layout.weekModulus) % layout.weekModulus;
        break;
      case Slot::Toc: raw = std::llround(tocSeconds / f.lsb); break;
      case Slot::Ura: raw = uraIndex(e.accuracy); break;
      case Slot::Sisa: raw = sisaIndex(e.accuracy); break;
      case Slot::FitFlag:
        // GPS: hours, more than 4 -> 1; QZSS: RINEX's flag itself.
        raw = e.sat.system == GnssSystem::Gps ? (e.fitInterval > 4.0 ? 1 : 0) : (e.fitInterval != 0.0 ? 1 : 0);
        break;
      case Slot::HealthBits:
        raw = e.health >= 0.0 && e.health < 65536.0 ? (static_cast<std::int64_t>(e.health) >> f.shift) & ((1 << f.bits) - 1)
                                                    : (1 << f.bits) - 1;
        break;
      case Slot::Spare: break;
    }
    const std::int64_t lo = f.isSigned ? -(std::int64_t{1} << (f.bits - 1)) : 0;
    const std::int64_t hi = f.isSigned ? (std::int64_t{1} << (f.bits - 1)) - 1 : (std::int64_t{1} << f.bits) - 1;
    if (raw < lo || raw > hi)
      return fail("a field of " + std::to_string(number) + " out of its " + std::to_string(f.bits) + "-bit range");
    if (f.isSigned) w.s(raw, f.bits);
    else w.u(static_cast<std::uint64_t>(raw), f.bits);
  }
  return w.bytes();
}

}  // namespace slipguard::gnss
