#include "slipguard/gnss/rtcm3_ephemeris.h"

#include "rtcm3_bits.h"
#include "slipguard/gnss/gps_lnav.h"

#include <cmath>

namespace slipguard::gnss {
namespace {
constexpr double kSemicircle = 3.1415926535898;  // IS-GPS-200's value of pi for semicircles
double sc(std::int64_t v, int exponent) { return static_cast<double>(v) * std::ldexp(1.0, exponent); }
double sc(std::uint64_t v, int exponent) { return static_cast<double>(v) * std::ldexp(1.0, exponent); }
}  // namespace

bool decodeRtcm3GpsEphemeris(const std::vector<std::uint8_t>& payload, const GpsTime& approximate,
                             KeplerEphemeris& e, std::string& problem) {
  detail::BitReader r(payload);
  e = KeplerEphemeris{};
  r.skip(12);                                               // DF002
  const int prn = static_cast<int>(r.u(6));                 // DF009
  const int truncatedWeek = static_cast<int>(r.u(10));      // DF076
  e.accuracy = gpsUraMetres(static_cast<int>(r.u(4)));      // DF077
  e.codesOnL2 = static_cast<double>(r.u(2));                // DF078
  e.idot = sc(r.s(14), -43) * kSemicircle;                  // DF079
  e.iode = static_cast<double>(r.u(8));                     // DF071
  const double tocSeconds = static_cast<double>(r.u(16)) * 16.0;  // DF081
  e.af2 = sc(r.s(8), -55);                                  // DF082
  e.af1 = sc(r.s(16), -43);                                 // DF083
  e.af0 = sc(r.s(22), -31);                                 // DF084
  e.iodc = static_cast<double>(r.u(10));                    // DF085
  e.crs = sc(r.s(16), -5);                                  // DF086
  e.deltaN = sc(r.s(16), -43) * kSemicircle;                // DF087
  e.m0 = sc(r.s(32), -31) * kSemicircle;                    // DF088
  e.cuc = sc(r.s(16), -29);                                 // DF089
  e.e = sc(r.u(32), -33);                                   // DF090
  e.cus = sc(r.s(16), -29);                                 // DF091
  e.sqrtA = sc(r.u(32), -19);                               // DF092
  e.toeSeconds = static_cast<double>(r.u(16)) * 16.0;       // DF093
  e.cic = sc(r.s(16), -29);                                 // DF094
  e.omega0 = sc(r.s(32), -31) * kSemicircle;                // DF095
  e.cis = sc(r.s(16), -29);                                 // DF096
  e.i0 = sc(r.s(32), -31) * kSemicircle;                    // DF097
  e.crc = sc(r.s(16), -5);                                  // DF098
  e.omega = sc(r.s(32), -31) * kSemicircle;                 // DF099
  e.omegaDot = sc(r.s(24), -43) * kSemicircle;              // DF100
  e.tgd1 = sc(r.s(8), -31);                                 // DF101
  e.health = static_cast<double>(r.u(6));                   // DF102
  e.l2pFlag = static_cast<double>(r.u(1));                  // DF103
  const int fitFlag = static_cast<int>(r.u(1));             // DF137
  if (r.overrun()) {
    problem = "1019 of " + std::to_string(payload.size()) + " bytes is too short (62 needed)";
    return false;
  }
  if (prn < 1 || prn > 32) {
    problem = "1019 for GPS PRN " + std::to_string(prn);
    return false;
  }
  e.sat = {GnssSystem::Gps, prn};
  // Fit interval (IS-GPS-200 20.3.4.4): flag 0 -> 4 h; 1 -> more than 4 h, by IODC (the table
  // gps_lnav.cpp applies; 1019 carries the same two fields).
  e.fitInterval = gpsFitIntervalHours(fitFlag, static_cast<int>(e.iodc));
  // The week: DF076 near the approximate time, then moved to toe's week when toe lies across a
  // week boundary from it (as gps_lnav.cpp does with the transmission time).
  const int week = resolveWeekRollover(truncatedWeek, 1024, approximate);
  setBroadcastTimes(e, week, approximate - GpsTime::fromWeekSow(week, 0.0), tocSeconds);
  return true;
}

bool decodeRtcm3BeidouEphemeris(const std::vector<std::uint8_t>& payload, const GpsTime& approximate,
                                KeplerEphemeris& e, std::string& problem) {
  detail::BitReader r(payload);
  e = KeplerEphemeris{};
  r.skip(12);                                                 // DF002
  const int prn = static_cast<int>(r.u(6));                   // DF488
  const int truncatedWeek = static_cast<int>(r.u(13));        // DF489, BDT week mod 8192
  e.accuracy = gpsUraMetres(static_cast<int>(r.u(4)));        // DF490 URAI (the GPS URA table)
  e.idot = sc(r.s(14), -43) * kSemicircle;                    // DF491
  e.iode = static_cast<double>(r.u(5));                       // DF492 AODE
  const double tocSeconds = static_cast<double>(r.u(17)) * 8.0;  // DF493, BDT
  e.af2 = sc(r.s(11), -66);                                   // DF494
  e.af1 = sc(r.s(22), -50);                                   // DF495
  e.af0 = sc(r.s(24), -33);                                   // DF496
  e.iodc = static_cast<double>(r.u(5));                       // DF497 AODC
  e.crs = sc(r.s(18), -6);                                    // DF498
  e.deltaN = sc(r.s(16), -43) * kSemicircle;                  // DF499
  e.m0 = sc(r.s(32), -31) * kSemicircle;                      // DF500
  e.cuc = sc(r.s(18), -31);                                   // DF501
  e.e = sc(r.u(32), -33);                                     // DF502
  e.cus = sc(r.s(18), -31);                                   // DF503
  e.sqrtA = sc(r.u(32), -19);                                 // DF504
  e.toeSeconds = static_cast<double>(r.u(17)) * 8.0;          // DF505, BDT
  e.cic = sc(r.s(18), -31);                                   // DF506
  e.omega0 = sc(r.s(32), -31) * kSemicircle;                  // DF507
  e.cis = sc(r.s(18), -31);                                   // DF508
  e.i0 = sc(r.s(32), -31) * kSemicircle;                      // DF509
  e.crc = sc(r.s(18), -6);                                    // DF510
  e.omega = sc(r.s(32), -31) * kSemicircle;                   // DF511
  e.omegaDot = sc(r.s(24), -43) * kSemicircle;                // DF512
  e.tgd1 = sc(r.s(10), 0) * 1e-10;                            // DF513, 0.1 ns
  e.tgd2 = sc(r.s(10), 0) * 1e-10;                            // DF514
  e.health = static_cast<double>(r.u(1));                     // DF515 SatH1
  if (r.overrun()) {
    problem = "1042 of " + std::to_string(payload.size()) + " bytes is too short (64 needed)";
    return false;
  }
  if (prn < 1 || prn > 63) {
    problem = "1042 for BeiDou PRN " + std::to_string(prn);
    return false;
  }
  e.sat = {GnssSystem::Beidou, prn};
  // BDT week nearest the approximate time, then toe's week as for 1019.
  const GpsTime approxBdt = approximate - kGpsMinusBdtSeconds;
  const int nearWeek = approxBdt.week() - kBdtWeekOffset;
  const int week = truncatedWeek + 8192 * static_cast<int>(std::lround((nearWeek - truncatedWeek) / 8192.0));
  setBroadcastTimes(e, week, approxBdt - GpsTime::fromWeekSow(week + kBdtWeekOffset, 0.0), tocSeconds, kBdtWeekOffset,
                    kGpsMinusBdtSeconds);
  return true;
}

}  // namespace slipguard::gnss
