#pragma once
// Broadcast ephemerides as RINEX navigation files carry them. All epochs are stored in GPST
// (BeiDou's BDT toc/toe are shifted by +14 s, GLONASS's UTC(SU) toc by the GPS-UTC leap
// seconds), so time differences t - toe are taken in one scale whatever the system.
// Field names follow RINEX 3.04 Table A6 (GPS), A8 (Galileo), A14 (BeiDou), A10 (GLONASS).
#include "slipguard/core/time.h"
#include "slipguard/gnss/types.h"

#include <Eigen/Core>

#include <string>

namespace slipguard::gnss {

/// Galileo navigation message type, from the "data sources" bits of the record (RINEX 3.04
/// Table A8: bit 0 I/NAV E1-B, bit 1 F/NAV E5a-I, bit 2 I/NAV E5b-I).
enum class GalileoNavType { None, INav, FNav };

/// A Kepler (GPS, QZSS, Galileo, BeiDou) broadcast ephemeris.
struct KeplerEphemeris {
  SatId sat;
  GpsTime toc;  // clock reference epoch (GPST)
  GpsTime toe;  // ephemeris reference epoch (GPST), from the system week and toe seconds
  double af0 = 0, af1 = 0, af2 = 0;  // s, s/s, s/s^2
  double iode = 0;     // IODE (GPS/QZSS), IODnav (Galileo), AODE (BeiDou)
  double crs = 0, deltaN = 0, m0 = 0;                  // m, rad/s, rad
  double cuc = 0, e = 0, cus = 0, sqrtA = 0;           // rad, -, rad, sqrt(m)
  double toeSeconds = 0;                               // toe, seconds of the system week
  double cic = 0, omega0 = 0, cis = 0;                 // rad
  double i0 = 0, crc = 0, omega = 0, omegaDot = 0;     // rad, m, rad, rad/s
  double idot = 0;                                     // rad/s
  double codesOnL2 = 0;   // GPS/QZSS codes on L2; Galileo data sources bits; BeiDou spare
  double week = 0;        // system week as in the file (GPS week for GPS/QZSS/Galileo, BDT week)
  double l2pFlag = 0;
  double accuracy = 0;    // SV accuracy / SISA / URA (m)
  double health = 0;      // SV health / Galileo SV health bits / BeiDou SatH1
  double tgd1 = 0;        // GPS/QZSS TGD; Galileo BGD E5a/E1; BeiDou TGD1 B1/B3 (s)
  double tgd2 = 0;        // Galileo BGD E5b/E1; BeiDou TGD2 B2/B3 (s); 0 for GPS/QZSS
  double iodc = 0;        // GPS/QZSS IODC; BeiDou AODC (the record's slot of tgd2 for BeiDou)
  double transmissionTime = 0;  // s of the system week
  double fitInterval = 0;       // GPS/QZSS: hours (0 -> 4 h); others unused
  GalileoNavType galileoNav = GalileoNavType::None;

  /// Half-width (s) of the interval around toe in which this ephemeris is used: the fit
  /// interval for GPS/QZSS (IS-GPS-200 20.3.3.4.3.1), 4 h for Galileo and 6 h for BeiDou
  /// (as RTKLIB 2.4.3 accepts them), since those messages carry no fit interval.
  double validityHalfWidth() const;
  /// True if the broadcast health says the satellite may be used.
  bool healthy() const;
  /// BeiDou GEO satellites (PRN 1-5 and 59-63) need the -5 deg frame rotation (BDS ICD 5.2.4.12).
  bool isBeidouGeo() const;
};

/// A GLONASS broadcast ephemeris: PZ-90 state vector at toe and luni-solar accelerations
/// (GLONASS ICD 5.1 section 4.4 and Appendix A.3.1.2).
struct GlonassEphemeris {
  SatId sat;
  GpsTime toe;               // epoch of the state (GPST)
  double minusTauN = 0;      // s; RINEX stores -TauN: clock bias = -TauN + GammaN (t - toe)
  double gammaN = 0;         // relative frequency bias
  double messageFrameTime = 0;  // s, message frame time (tk) as the file gives it
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // m, PZ-90
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // m/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // m/s^2 (luni-solar)
  double health = 0;
  int frequencyChannel = 0;  // k, -7..6
  double ageOfInformation = 0;  // days

  /// GLONASS states are broadcast every 30 min; integrate at most 30 min from toe (RTKLIB's
  /// limit too): beyond it the constant luni-solar acceleration model degrades quickly.
  static constexpr double kValidityHalfWidth = 1800.0;
  bool healthy() const { return health == 0; }
};

/// Single-frequency group delay (s) to subtract from a pseudorange measured on `code` (RINEX
/// 3 name, e.g. "C1C"): GPS/QZSS TGD scaled by (f1/f)^2 (IS-GPS-200 20.3.3.3.3.2); Galileo
/// BGD E5b/E1 for E1 (I/NAV), BGD E5a/E1 scaled for E5a, BGD E5b/E1 scaled for E5b (Galileo OS
/// SIS ICD 5.1.5); BeiDou TGD1 for B1I, TGD2 for B2I, 0 for B3I (BDS ICD 5.2.4.10). Returns 0
/// for signals not covered. The corrected code is P - c * groupDelay.
double groupDelay(const KeplerEphemeris& eph, const std::string& code);

/// A decoded broadcast record's times, from the week and second of week of its transmission and
/// its toc second, all in the record's own time scale: the week moves to toe's week where toe
/// lies across a week boundary from the transmission (RINEX's week "to go with TOE"), and the
/// transmission time is counted from that week; toe and toc on that week, toc within half a
/// week of toe. `weekOffset` and `toGpstSeconds` map the scale's week and time to GPST (0 for
/// GPS and Galileo; BeiDou: kBdtWeekOffset and 14 s). Sets week, transmissionTime, toe, toc.
void setBroadcastTimes(KeplerEphemeris& e, int week, double transmission, double tocSeconds, int weekOffset = 0,
                       double toGpstSeconds = 0.0);

}  // namespace slipguard::gnss
