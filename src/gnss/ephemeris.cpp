#include "slipguard/gnss/ephemeris.h"

#include "slipguard/core/constants.h"

namespace slipguard::gnss {

namespace {
/// Health words are small bit fields; anything outside [0, 2^30) read from a file is "unhealthy
/// in every bit" rather than an out-of-range float-to-int conversion.
int healthBits(double health) { return health >= 0.0 && health < 1073741824.0 ? static_cast<int>(health) : ~0; }
}  // namespace

double KeplerEphemeris::validityHalfWidth() const {
  switch (sat.system) {
    case GnssSystem::Gps: {
      // IS-GPS-200 20.3.3.4.3.1: fit interval in hours (4 h nominal; 6, 8, 14, 26 ... h), 0 when
      // unknown (RINEX 2.11 Table A4). Some converters write the one-bit fit interval flag
      // instead (1 = "more than 4 h"): anything below 4 h is no fit interval, use the nominal
      // 4 h rather than drop every satellite 30 min from its toe.
      const double hours = fitInterval >= 4.0 ? fitInterval : 4.0;
      return 0.5 * hours * 3600.0;
    }
    case GnssSystem::Qzss: return 7200.0;     // IS-QZSS: fit interval flag 0 = 2 h; RTKLIB uses 2 h
    case GnssSystem::Galileo: return 4.0 * 3600.0;
    case GnssSystem::Beidou: return 6.0 * 3600.0;
    default: return 7200.0;
  }
}

bool KeplerEphemeris::healthy() const {
  if (sat.system == GnssSystem::Galileo) {
    // RINEX 3.04 Table A8 health bits: 0 E1-B DVS, 1-2 E1-B HS, 3 E5a DVS, 4-5 E5a HS,
    // 6 E5b DVS, 7-8 E5b HS. I/NAV serves E1/E5b, F/NAV serves E5a.
    const int bits = healthBits(health);
    const int mask = galileoNav == GalileoNavType::FNav ? 0x038 : 0x1C7;
    return (bits & mask) == 0;
  }
  if (sat.system == GnssSystem::Qzss) {
    // QZSS LNAV health bit 0 flags the L6 (LEX) signal, not the ranging signals we use
    // (IS-QZSS-PNT 4.1.2.3; RTKLIB masks it the same way).
    return (healthBits(health) & ~1) == 0;
  }
  return health == 0.0;
}

bool KeplerEphemeris::isBeidouGeo() const {
  return sat.system == GnssSystem::Beidou && (sat.prn <= 5 || (sat.prn >= 59 && sat.prn <= 63));
}

double groupDelay(const KeplerEphemeris& eph, const std::string& code) {
  if (code.size() < 2) return 0.0;
  const char band = code[1];
  using namespace constants;
  const auto scaled = [](double delay, double fRef, double f) { return delay * (fRef / f) * (fRef / f); };
  switch (eph.sat.system) {
    case GnssSystem::Gps:
    case GnssSystem::Qzss:
      // IS-GPS-200 20.3.3.3.3.2: P_L1 corrected by TGD, P_L2 by gamma TGD, gamma = (f1/f2)^2.
      if (band == '1') return eph.tgd1;
      if (band == '2') return scaled(eph.tgd1, kFreqL1, kFreqL2);
      return 0.0;
    case GnssSystem::Galileo:
      // Galileo OS SIS ICD 5.1.5: E1 single-frequency uses BGD(E1,E5a) with F/NAV clocks and
      // BGD(E1,E5b) with I/NAV clocks; E5a/E5b scale by (f1/f)^2.
      if (band == '1') return eph.galileoNav == GalileoNavType::FNav ? eph.tgd1 : eph.tgd2;
      if (band == '5') return scaled(eph.tgd1, kFreqL1, kFreqL5);
      if (band == '7') return scaled(eph.tgd2, kFreqL1, kFreqE5b);
      return 0.0;
    case GnssSystem::Beidou:
      // BDS ICD B1I/B3I 5.2.4.10: clock refers to B3I; B1I subtracts TGD1, B2I TGD2. B1I is
      // band 2 (RINEX 3.03+; the reader renames 3.02's band-1 B1I codes); band 1 is B1C, whose
      // group delay (TGD_B1Cp, CNAV1) D1/D2 records do not carry: not covered, 0.
      if (band == '2') return eph.tgd1;
      if (band == '7') return eph.tgd2;
      return 0.0;
    default: return 0.0;
  }
}

void setBroadcastTimes(KeplerEphemeris& e, int week, double transmission, double tocSeconds, int weekOffset,
                       double toGpstSeconds) {
  if (e.toeSeconds < transmission - 302400.0) {
    ++week;
    transmission -= 604800.0;
  } else if (e.toeSeconds > transmission + 302400.0) {
    --week;
    transmission += 604800.0;
  }
  e.week = week;
  e.transmissionTime = transmission;
  e.toe = GpsTime::fromWeekSow(week + weekOffset, e.toeSeconds) + toGpstSeconds;
  e.toc = GpsTime::fromWeekSow(week + weekOffset, tocSeconds) + toGpstSeconds;
  if (e.toc - e.toe > 302400.0) e.toc = e.toc - 604800.0;
  if (e.toc - e.toe < -302400.0) e.toc = e.toc + 604800.0;
}

}  // namespace slipguard::gnss
