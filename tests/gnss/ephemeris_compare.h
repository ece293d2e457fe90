#pragma once
// Field-by-field comparison of two sets of broadcast ephemerides (Kepler and GLONASS), for the
// RTCM 3 ephemeris tests: each reference record is looked up in the other set by satellite, toe,
// issue (and Galileo navigation type), and every field compared within a tolerance: half of the
// RTCM 3 field's scale factor where one side went through an encoder (`AtResolution`), or RINEX's
// 12 printed digits where both sides decoded the same bits (`SameBits`). The scale factors here
// are restated from RTCM 10403.3 independently of src/gnss/rtcm3_ephemeris.cpp.
#include "slipguard/gnss/galileo_inav.h"
#include "slipguard/gnss/gps_lnav.h"
#include "slipguard/gnss/rinex_nav.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace slipguard::test {

enum class EphemerisTolerance { AtResolution, SameBits };

struct EphemerisAgreement {
  std::size_t compared = 0, unmatched = 0, fieldsOutside = 0;
  double worstRatio = 0.0;  // largest |difference| / tolerance over every field compared
  std::string worstField, firstProblems;
};

namespace detail_compare {

constexpr double kPi = 3.1415926535898;

// The scale factor of each real-valued field of a Kepler message, by system.
inline std::map<std::string, double> keplerLsb(gnss::GnssSystem s) {
  const auto p = [](int e) { return std::ldexp(1.0, e); };
  const bool bds = s == gnss::GnssSystem::Beidou, gal = s == gnss::GnssSystem::Galileo;
  return {{"af0", p(gal ? -34 : bds ? -33 : -31)}, {"af1", p(gal ? -46 : bds ? -50 : -43)},
          {"af2", p(gal ? -59 : bds ? -66 : -55)}, {"crs", p(bds ? -6 : -5)},
          {"crc", p(bds ? -6 : -5)},               {"cuc", p(bds ? -31 : -29)},
          {"cus", p(bds ? -31 : -29)},             {"cic", p(bds ? -31 : -29)},
          {"cis", p(bds ? -31 : -29)},             {"deltaN", p(-43) * kPi},
          {"omegaDot", p(-43) * kPi},              {"idot", p(-43) * kPi},
          {"m0", p(-31) * kPi},                    {"omega0", p(-31) * kPi},
          {"i0", p(-31) * kPi},                    {"omega", p(-31) * kPi},
          {"e", p(-33)},                           {"sqrtA", p(-19)},
          {"tgd1", bds ? 1e-10 : p(gal ? -32 : -31)}, {"tgd2", bds ? 1e-10 : p(-32)}};
}

inline std::map<std::string, double> keplerValues(const gnss::KeplerEphemeris& e) {
  return {{"af0", e.af0},       {"af1", e.af1},     {"af2", e.af2},   {"crs", e.crs},         {"crc", e.crc},
          {"cuc", e.cuc},       {"cus", e.cus},     {"cic", e.cic},   {"cis", e.cis},         {"deltaN", e.deltaN},
          {"omegaDot", e.omegaDot}, {"idot", e.idot}, {"m0", e.m0},   {"omega0", e.omega0},   {"i0", e.i0},
          {"omega", e.omega},   {"e", e.e},         {"sqrtA", e.sqrtA}, {"tgd1", e.tgd1},     {"tgd2", e.tgd2},
          {"iode", e.iode},     {"toeSeconds", e.toeSeconds}, {"week", e.week}, {"health", e.health},
          {"codesOnL2", e.codesOnL2}, {"iodc", e.sat.system == gnss::GnssSystem::Galileo ? 0.0 : e.iodc}};
}

class Collector {
 public:
  Collector(EphemerisAgreement& a) : a_(a) {}
  void field(const std::string& id, const std::string& name, double got, double want, double lsb, EphemerisTolerance t) {
    const double printed = 1e-11 * std::abs(want) + 1e-300;  // RINEX D19.12: 12 significant digits
    const double tolerance = (t == EphemerisTolerance::AtResolution ? 0.5 * lsb * (1 + 1e-9) : 0.0) + printed;
    const double ratio = std::abs(got - want) / tolerance;
    if (ratio > a_.worstRatio) a_.worstRatio = ratio, a_.worstField = id + name;
    if (ratio > 1.0) {
      std::ostringstream o;
      o.precision(13);
      o << id << name << ": " << got << " vs " << want;
      problem(o.str());
    }
  }
  void problem(const std::string& what) {
    if (a_.fieldsOutside++ < 8) a_.firstProblems += what + "\n";
  }

 private:
  EphemerisAgreement& a_;
};

}  // namespace detail_compare

// One pair of Kepler records into `a`.
inline void compareKeplerPair(const gnss::KeplerEphemeris& g, const gnss::KeplerEphemeris& w, EphemerisTolerance t,
                              bool gotByRtklib, bool wantByRtklib, EphemerisAgreement& a) {
  detail_compare::Collector c(a);
  const std::string id = w.sat.toString() + " " + w.toe.toCalendarString(0) + " ";
  const auto lsb = detail_compare::keplerLsb(w.sat.system);
  const auto gv = detail_compare::keplerValues(g), wv = detail_compare::keplerValues(w);
  for (const auto& [name, value] : wv) {
    if (name == "codesOnL2" && w.sat.system == gnss::GnssSystem::Beidou) continue;  // a spare in RINEX
    // Galileo's data sources: 1045 / 1046 carry only the message type (F/NAV 258, I/NAV 517), so
    // an I/NAV record of E5b alone (516) or E1-B alone (513) comes back as 517.
    if (name == "codesOnL2" && w.sat.system == gnss::GnssSystem::Galileo && t == EphemerisTolerance::AtResolution)
      continue;
    const auto it = lsb.find(name);
    c.field(id, name, gv.at(name), value, it == lsb.end() ? 0.0 : it->second, t);  // integers: exact
  }
  if (g.toc != w.toc) c.problem(id + "toc " + g.toc.toCalendarString(0));
  if (w.sat.system == gnss::GnssSystem::Gps) c.field(id, "l2pFlag", g.l2pFlag, w.l2pFlag, 0.0, t);
  // Accuracy: through an encoder, the nominal value of the smallest URA / SISA class holding the
  // input (RINEX 2's 0.0 m becomes URA 0, 2.0 m); else equal.
  double accuracy = w.accuracy;
  if (t == EphemerisTolerance::AtResolution) {
    const bool gal = w.sat.system == gnss::GnssSystem::Galileo;
    accuracy = gal ? gnss::galileoSisaMetres(255) : gnss::gpsUraMetres(15);
    for (int i = gal ? 125 : 14; i >= 0; --i) {
      const double nominal = gal ? gnss::galileoSisaMetres(i) : gnss::gpsUraMetres(i);
      if (w.accuracy >= 0.0 && nominal >= w.accuracy - 1e-9) accuracy = nominal;
    }
  }
  if (std::abs(g.accuracy - accuracy) > 1e-9)
    c.problem(id + "accuracy " + std::to_string(g.accuracy) + " vs " + std::to_string(w.accuracy));
  if (w.sat.system == gnss::GnssSystem::Gps || w.sat.system == gnss::GnssSystem::Qzss) {
    const bool qzss = w.sat.system == gnss::GnssSystem::Qzss;
    const auto flag = [&](double fit, bool rtklib) {
      if (rtklib && !qzss) return fit == 0.0;  // RTKLIB, GPS: 0 for flag 1
      return qzss ? fit != 0.0 : fit > 4.0;   // RINEX: QZSS the flag, GPS hours
    };
    if (flag(g.fitInterval, gotByRtklib) != flag(w.fitInterval, wantByRtklib))
      c.problem(id + "fit interval " + std::to_string(g.fitInterval) + " vs " + std::to_string(w.fitInterval));
  }
}

/// Compares `got` against every Kepler record of `want`; of several records of one satellite,
/// toe, issue and navigation type in `got` (receivers log repeats that differ, e.g. in the BGDs)
/// the one agreeing best. `gotByRtklib` / `wantByRtklib`: that side decoded by RTKLIB 2.4.3,
/// which writes a GPS fit interval of 4 h / 0 for the flag 0 / 1 (RINEX 3.04: hours, here 4 h /
/// more); QZSS, the flag itself in both.
inline EphemerisAgreement compareKepler(const std::vector<gnss::KeplerEphemeris>& got,
                                        const std::vector<gnss::KeplerEphemeris>& want, EphemerisTolerance t,
                                        bool gotByRtklib = false, bool wantByRtklib = false) {
  EphemerisAgreement a;
  for (const auto& w : want) {
    std::optional<EphemerisAgreement> best;
    for (const auto& o : got) {
      if (!(o.sat == w.sat && o.toe == w.toe && o.iode == w.iode && o.galileoNav == w.galileoNav)) continue;
      EphemerisAgreement one;
      compareKeplerPair(o, w, t, gotByRtklib, wantByRtklib, one);
      if (!best || one.fieldsOutside < best->fieldsOutside ||
          (one.fieldsOutside == best->fieldsOutside && one.worstRatio < best->worstRatio))
        best = one;
    }
    if (!best) {
      if (a.unmatched++ < 4) a.firstProblems += w.sat.toString() + " toe " + w.toe.toCalendarString(0) + " not found\n";
      continue;
    }
    ++a.compared;
    if (best->worstRatio > a.worstRatio) a.worstRatio = best->worstRatio, a.worstField = best->worstField;
    if (a.fieldsOutside < 8) a.firstProblems += best->firstProblems;
    a.fieldsOutside += best->fieldsOutside;
  }
  return a;
}

/// The same for GLONASS records (matched by slot and toe). `withAge`: compare E_n (RTKLIB 2.4.3
/// does not decode DF126 and writes 0).
inline EphemerisAgreement compareGlonass(const std::vector<gnss::GlonassEphemeris>& got,
                                         const std::vector<gnss::GlonassEphemeris>& want, EphemerisTolerance t,
                                         bool withAge = true) {
  EphemerisAgreement a;
  detail_compare::Collector c(a);
  for (const auto& w : want) {
    const auto it = std::find_if(got.begin(), got.end(), [&](const auto& o) { return o.sat == w.sat && o.toe == w.toe; });
    if (it == got.end()) {
      if (a.unmatched++ < 4) a.firstProblems += w.sat.toString() + " toe " + w.toe.toCalendarString(0) + " not found\n";
      continue;
    }
    ++a.compared;
    const std::string id = w.sat.toString() + " " + w.toe.toCalendarString(0) + " ";
    const std::string axes = "xyz";
    for (int i = 0; i < 3; ++i) {
      c.field(id, std::string("position ") + axes[i], it->position[i], w.position[i], std::ldexp(1.0, -11) * 1e3, t);
      c.field(id, std::string("velocity ") + axes[i], it->velocity[i], w.velocity[i], std::ldexp(1.0, -20) * 1e3, t);
      c.field(id, std::string("acceleration ") + axes[i], it->acceleration[i], w.acceleration[i],
              std::ldexp(1.0, -30) * 1e3, t);
    }
    c.field(id, "minusTauN", it->minusTauN, w.minusTauN, std::ldexp(1.0, -30), t);
    c.field(id, "gammaN", it->gammaN, w.gammaN, std::ldexp(1.0, -40), t);
    c.field(id, "frameTime", it->messageFrameTime, w.messageFrameTime, 30.0, t);
    c.field(id, "channel", it->frequencyChannel, w.frequencyChannel, 0.0, t);
    c.field(id, "health", it->health, w.health, 0.0, t);
    if (withAge) c.field(id, "age", it->ageOfInformation, w.ageOfInformation, 0.0, t);
  }
  return a;
}

inline std::string describe(const std::string& what, const EphemerisAgreement& a) {
  std::ostringstream o;
  o << "[ measured ] " << what << ": " << a.compared << " compared, " << a.unmatched << " not found, "
    << a.fieldsOutside << " fields outside the tolerance; worst |difference| / tolerance " << a.worstRatio << " ("
    << a.worstField << ")\n"
    << a.firstProblems;
  return o.str();
}

}  // namespace slipguard::test
