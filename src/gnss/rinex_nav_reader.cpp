// RINEX navigation reader, 3.0x and 2.1x. Records are read by fixed columns (RINEX 3.04
// section 5.4 / Tables A5-A14; RINEX 2.11 Tables A4, A11): a record whose numbers do not parse
// is skipped with a counted warning; structural problems of the header stop the read.
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rinex_input.h"

#include "rinex_nav_fields.h"
#include "slipguard/core/error.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace slipguard::gnss {

namespace {

using detail::navField;
using detail::navIntField;

constexpr double kHalfWeek = 302400.0;

std::string label(const std::string& line) { return line.size() > 60 ? line.substr(60) : std::string(); }
bool hasLabel(const std::string& line, const char* text) { return label(line).rfind(text, 0) == 0; }

/// Seconds-of-week `sow` in the week of `near` (same time scale), moved by a week if needed so
/// that it lies within half a week of `near`: broadcast week numbers are unreliable (mod 1024,
/// or the week of transmission rather than of toe), toc is not.
GpsTime weekTimeNear(double sow, const GpsTime& near) {
  GpsTime t = GpsTime::fromWeekSow(near.week(), sow);
  const double d = t - near;
  if (d > kHalfWeek) t = t - static_cast<double>(GpsTime::kSecondsPerWeek);
  if (d < -kHalfWeek) t = t + static_cast<double>(GpsTime::kSecondsPerWeek);
  return t;
}

class NavParser {
 public:
  NavParser(const std::string& text, std::string name, WarningLog* warnings)
      : name_(std::move(name)), warnings_(warnings) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines_.push_back(line);
    }
  }

  NavigationData parse() {
    if (lines_.empty() || std::all_of(lines_.begin(), lines_.end(), [](const std::string& l) {
          return l.find_first_not_of(" \t") == std::string::npos;
        }))
      throw Error("empty navigation file", name_, 1);
    std::size_t i = parseHeader();
    while (i < lines_.size()) {
      if (lines_[i].find_first_not_of(" \t") == std::string::npos) {
        ++i;
        continue;
      }
      i = version3_ ? parseRecord3(i) : parseRecord2(i);
    }
    return nav_;
  }

 private:
  void warn(std::size_t index, const std::string& what) {
    if (warnings_) warnings_->warn("rinex_nav", what, name_, static_cast<long>(index + 1));
  }
  [[noreturn]] void fail(std::size_t index, const std::string& what) const {
    throw Error(what, name_, static_cast<long>(index + 1));
  }

  std::size_t parseHeader() {
    const std::string& first = lines_[0];
    if (!hasLabel(first, "RINEX VERSION / TYPE"))
      fail(0, "expected 'RINEX VERSION / TYPE' on the first line of a RINEX navigation file");
    const auto version = navField(first, 0, 9);
    if (!version || *version < 2.0 || *version >= 4.0)
      fail(0, "unsupported RINEX version '" + first.substr(0, 9) + "' (expected 2.1x or 3.0x)");
    nav_.version = *version;
    version3_ = *version >= 3.0;
    const char type = first.size() > 20 ? first[20] : ' ';
    if (version3_) {
      if (type != 'N') fail(0, std::string("not a navigation file (file type '") + type + "', expected 'N')");
    } else {
      if (type == 'N') rinex2System_ = 'G';
      else if (type == 'G') rinex2System_ = 'R';
      else if (type == 'H') rinex2System_ = 'S';
      else fail(0, std::string("not a RINEX 2 navigation file (file type '") + type + "', expected N, G or H)");
    }
    for (std::size_t i = 1; i < lines_.size(); ++i) {
      const std::string& line = lines_[i];
      if (hasLabel(line, "END OF HEADER")) return i + 1;
      if (hasLabel(line, "IONOSPHERIC CORR")) parseIono3(i);
      else if (hasLabel(line, "ION ALPHA")) parseIono2(i, nav_.ionosphere.gpsAlpha);
      else if (hasLabel(line, "ION BETA")) parseIono2(i, nav_.ionosphere.gpsBeta), nav_.ionosphere.hasGpsKlobuchar = true;
      else if (hasLabel(line, "TIME SYSTEM CORR")) parseTimeCorr3(i);
      else if (hasLabel(line, "DELTA-UTC: A0,A1,T,W")) parseDeltaUtc2(i);
      else if (hasLabel(line, "LEAP SECONDS")) {
        const auto leap = navIntField(line, 0, 6);
        if (!leap) fail(i, "garbled LEAP SECONDS value '" + line.substr(0, 6) + "'");
        nav_.leapSeconds = *leap;
      }
    }
    fail(lines_.size() - 1, "no END OF HEADER line in navigation file");
  }

  std::array<double, 4> fields(std::size_t i, std::size_t start, std::size_t width, int count) {
    std::array<double, 4> v{};
    for (int k = 0; k < count; ++k) {
      const auto x = navField(lines_[i], start + k * width, width);
      if (!x) fail(i, "garbled number in header line '" + lines_[i].substr(0, 60) + "'");
      v[k] = *x;
    }
    return v;
  }

  void parseIono3(std::size_t i) {
    const std::string kind = lines_[i].substr(0, 4);
    auto& io = nav_.ionosphere;
    if (kind == "GAL ") {
      const auto v = fields(i, 5, 12, 3);
      io.galileoAi = {v[0], v[1], v[2]};
      io.hasGalileoNequick = true;
    } else if (kind == "GPSA") io.gpsAlpha = fields(i, 5, 12, 4);
    else if (kind == "GPSB") io.gpsBeta = fields(i, 5, 12, 4), io.hasGpsKlobuchar = true;
    else if (kind == "BDSA") io.beidouAlpha = fields(i, 5, 12, 4);
    else if (kind == "BDSB") io.beidouBeta = fields(i, 5, 12, 4), io.hasBeidouKlobuchar = true;
    else if (kind == "QZSA") io.qzssAlpha = fields(i, 5, 12, 4);
    else if (kind == "QZSB") io.qzssBeta = fields(i, 5, 12, 4), io.hasQzssKlobuchar = true;
    else warn(i, "unknown IONOSPHERIC CORR type '" + kind + "' ignored");
  }

  void parseIono2(std::size_t i, std::array<double, 4>& target) { target = fields(i, 2, 12, 4); }

  void parseTimeCorr3(std::size_t i) {
    const std::string& line = lines_[i];
    TimeSystemCorrection c;
    c.type = line.substr(0, 4);
    const auto a0 = navField(line, 5, 17), a1 = navField(line, 22, 16);
    const auto t = navIntField(line, 38, 7), w = navIntField(line, 45, 5);
    if (!a0 || !a1 || !t || !w) fail(i, "garbled TIME SYSTEM CORR line");
    c.a0 = *a0, c.a1 = *a1, c.referenceSeconds = *t, c.referenceWeek = *w;
    nav_.timeCorrections.push_back(c);
  }

  void parseDeltaUtc2(std::size_t i) {
    const std::string& line = lines_[i];
    TimeSystemCorrection c;
    c.type = "GPUT";
    const auto a0 = navField(line, 3, 19), a1 = navField(line, 22, 19);
    const auto t = navIntField(line, 41, 9), w = navIntField(line, 50, 9);
    if (!a0 || !a1 || !t || !w) fail(i, "garbled DELTA-UTC line");
    c.a0 = *a0, c.a1 = *a1, c.referenceSeconds = *t, c.referenceWeek = *w;
    nav_.timeCorrections.push_back(c);
  }

  static int orbitLineCount(char system, double version) {
    switch (system) {
      case 'G': case 'E': case 'C': case 'J': case 'I': return 7;
      case 'R': return version >= 3.05 ? 4 : 3;
      case 'S': return 3;
      default: return -1;
    }
  }

  /// Reads `count` continuation lines after `i` into v[4..]; returns false (after a warning)
  /// if the record is cut short by the next record or the end of the file.
  bool readOrbitLines(std::size_t i, int count, std::size_t fieldStart, std::vector<double>& v, bool& garbled) {
    garbled = false;
    for (int k = 1; k <= count; ++k) {
      const std::size_t li = i + k;
      // One warning per record: a garbled number already warned about it.
      if (li >= lines_.size()) {
        if (!garbled) warn(i, "navigation record cut short by the end of the file; skipped");
        return false;
      }
      const std::string& line = lines_[li];
      // Continuation lines start with blanks; a record start here means a truncated record.
      const std::size_t lead = version3_ ? 4 : 3;
      if (line.substr(0, std::min(lead, line.size())).find_first_not_of(' ') != std::string::npos) {
        if (!garbled)
          warn(i, "navigation record has " + std::to_string(k - 1) + " of " + std::to_string(count) +
                      " orbit lines; skipped");
        return false;
      }
      for (int f = 0; f < 4; ++f) {
        const auto x = navField(line, fieldStart + 19 * f, 19);
        if (!x) {
          if (!garbled) warn(li, "garbled number '" + line.substr(std::min(line.size(), fieldStart + 19 * f), 19) +
                                     "' in navigation record; record skipped");
          garbled = true;
        } else {
          v[4 * k + f] = *x;
        }
      }
    }
    return true;
  }

  std::size_t parseRecord3(std::size_t i) {
    const std::string& line = lines_[i];
    const char system = line[0];
    const int orbitLines = orbitLineCount(system, nav_.version);
    if (orbitLines < 0 || line.size() < 23) {
      warn(i, "unrecognised navigation record start '" + line.substr(0, std::min<std::size_t>(line.size(), 23)) +
                  "'; skipped to the next record");
      return nextRecordStart(i);
    }
    if (system == 'S' || system == 'I') {
      ++nav_.skippedRecords;
      return std::min(lines_.size(), i + 1 + orbitLines);
    }
    const auto prn = navIntField(line, 1, 2, -1);
    const auto year = navIntField(line, 4, 4, -1), month = navIntField(line, 9, 2, -1),
               day = navIntField(line, 12, 2, -1), hour = navIntField(line, 15, 2, -1),
               minute = navIntField(line, 18, 2, -1), second = navIntField(line, 21, 2, -1);
    if (!(prn && year && month && day && hour && minute && second && *prn > 0)) return skipGarbledStart(i);
    const CalendarTime epoch{*year, *month, *day, *hour, *minute, static_cast<double>(*second)};
    return parseRecordBody(i, SatId{static_cast<GnssSystem>(system), *prn}, epoch, 23, orbitLines, 4);
  }

  std::size_t parseRecord2(std::size_t i) {
    const std::string& line = lines_[i];
    const int orbitLines = rinex2System_ == 'G' ? 7 : 3;
    if (rinex2System_ == 'S') {
      ++nav_.skippedRecords;
      return std::min(lines_.size(), i + 1 + orbitLines);
    }
    const auto prn = navIntField(line, 0, 2, -1);
    const auto yy = navIntField(line, 3, 2, -1), month = navIntField(line, 6, 2, -1),
               day = navIntField(line, 9, 2, -1), hour = navIntField(line, 12, 2, -1),
               minute = navIntField(line, 15, 2, -1);
    const auto second = navField(line, 17, 5);
    if (!(prn && yy && month && day && hour && minute && second && *prn > 0 && *yy >= 0)) return skipGarbledStart(i);
    // Two-digit years (RINEX 2.11 Table A4): 80-99 -> 19xx, 00-79 -> 20xx.
    const CalendarTime epoch{*yy < 80 ? 2000 + *yy : 1900 + *yy, *month, *day, *hour, *minute, *second};
    return parseRecordBody(i, SatId{static_cast<GnssSystem>(rinex2System_), *prn}, epoch, 22, orbitLines, 3);
  }

  std::size_t skipGarbledStart(std::size_t i) {
    const std::string& line = lines_[i];
    warn(i, "garbled navigation record header '" + line.substr(0, std::min<std::size_t>(line.size(), 80)) + "'; skipped");
    return nextRecordStart(i);
  }

  /// The rest of a record whose satellite and epoch are read: the three clock fields of its
  /// first line from `clockColumn` (D19.12 each), `orbitLines` continuation lines of four
  /// D19.12 fields from `orbitColumn`, then the ephemeris is stored. Returns the next line.
  std::size_t parseRecordBody(std::size_t i, const SatId& sat, const CalendarTime& epoch, std::size_t clockColumn,
                              int orbitLines, std::size_t orbitColumn) {
    std::vector<double> v(4 * (orbitLines + 1), 0.0);
    for (int f = 0; f < 3; ++f) {
      const auto x = navField(lines_[i], clockColumn + 19 * f, 19);
      if (!x) return skipGarbledStart(i);
      v[1 + f] = *x;
    }
    bool garbled = false;
    if (!readOrbitLines(i, orbitLines, orbitColumn, v, garbled)) return nextRecordStart(i);
    const std::size_t next = i + 1 + orbitLines;
    if (garbled) return next;
    if (!plausibleEpoch(epoch)) {
      warn(i, "impossible epoch in navigation record; skipped");
      return next;
    }
    store(i, sat, epoch, v);
    return next;
  }

  static bool plausibleEpoch(const CalendarTime& c) {
    return c.year >= 1980 && c.year <= 2100 && c.month >= 1 && c.month <= 12 && c.day >= 1 && c.day <= 31 &&
           c.hour >= 0 && c.hour <= 23 && c.minute >= 0 && c.minute <= 59 && c.second >= 0 && c.second < 61;
  }

  /// The next line that starts a record (a non-blank first column), after `i`.
  std::size_t nextRecordStart(std::size_t i) const {
    std::size_t j = i + 1;
    while (j < lines_.size() && (lines_[j].empty() || lines_[j][0] == ' ')) ++j;
    return j;
  }

  void store(std::size_t i, const SatId& sat, const CalendarTime& epoch, const std::vector<double>& v) {
    if (sat.system == GnssSystem::Glonass) {
      storeGlonass(i, sat, epoch, v);
      return;
    }
    KeplerEphemeris e;
    e.sat = sat;
    // RINEX epochs are in the system's own time: BDT for BeiDou (GPST - 14 s), GPST/GST else.
    const bool beidou = sat.system == GnssSystem::Beidou;
    const double toSystem = beidou ? -kGpsMinusBdtSeconds : 0.0;
    e.toc = GpsTime::fromCalendar(epoch) - toSystem;
    e.af0 = v[1], e.af1 = v[2], e.af2 = v[3];
    e.iode = v[4], e.crs = v[5], e.deltaN = v[6], e.m0 = v[7];
    e.cuc = v[8], e.e = v[9], e.cus = v[10], e.sqrtA = v[11];
    e.toeSeconds = v[12], e.cic = v[13], e.omega0 = v[14], e.cis = v[15];
    e.i0 = v[16], e.crc = v[17], e.omega = v[18], e.omegaDot = v[19];
    e.idot = v[20], e.codesOnL2 = v[21], e.week = v[22], e.l2pFlag = v[23];
    e.accuracy = v[24], e.health = v[25], e.tgd1 = v[26];
    if (sat.system == GnssSystem::Gps || sat.system == GnssSystem::Qzss) e.iodc = v[27];
    else e.tgd2 = v[27];
    e.transmissionTime = v[28];
    if (sat.system == GnssSystem::Beidou) e.iodc = v[29];
    else if (sat.system == GnssSystem::Gps || sat.system == GnssSystem::Qzss) e.fitInterval = v[29];
    if (sat.system == GnssSystem::Galileo) {
      const int sources = e.codesOnL2 >= 0 && e.codesOnL2 < 65536 ? static_cast<int>(e.codesOnL2) : 0;
      if (sources & 0x5) e.galileoNav = GalileoNavType::INav;
      else if (sources & 0x2) e.galileoNav = GalileoNavType::FNav;
    }
    if (!(e.sqrtA > 1000.0 && e.sqrtA < 10000.0) || !(e.e >= 0.0 && e.e < 0.5) || e.toeSeconds < 0 ||
        e.toeSeconds >= 604800.0) {
      warn(i, "implausible orbit (sqrt(A) " + std::to_string(e.sqrtA) + ", e " + std::to_string(e.e) +
                  ", toe " + std::to_string(e.toeSeconds) + ") for " + sat.toString() + "; skipped");
      return;
    }
    const GpsTime tocSystem = e.toc + toSystem;
    e.toe = weekTimeNear(e.toeSeconds, tocSystem) - toSystem;
    nav_.kepler.push_back(e);
  }

  void storeGlonass(std::size_t i, const SatId& sat, const CalendarTime& epoch, const std::vector<double>& v) {
    GlonassEphemeris g;
    g.sat = sat;
    g.toe = GpsTime::fromUtc(epoch);  // GLONASS records are stamped in UTC
    g.minusTauN = v[1], g.gammaN = v[2], g.messageFrameTime = v[3];
    g.position = Eigen::Vector3d(v[4], v[8], v[12]) * 1e3;
    g.velocity = Eigen::Vector3d(v[5], v[9], v[13]) * 1e3;
    g.acceleration = Eigen::Vector3d(v[6], v[10], v[14]) * 1e3;
    g.health = v[7];
    g.frequencyChannel = std::fabs(v[11]) < 100.0 ? static_cast<int>(std::lround(v[11])) : 100;  // 100: rejected below
    g.ageOfInformation = v[15];
    const double r = g.position.norm();
    if (!(r > 2.0e7 && r < 3.0e7) || g.frequencyChannel < -7 || g.frequencyChannel > 13) {
      warn(i, "implausible GLONASS state (|r| " + std::to_string(r) + " m, k " + std::to_string(g.frequencyChannel) +
                  ") for " + sat.toString() + "; skipped");
      return;
    }
    nav_.glonass.push_back(g);
  }

  std::string name_;
  WarningLog* warnings_;
  std::vector<std::string> lines_;
  NavigationData nav_;
  bool version3_ = true;
  char rinex2System_ = 'G';
};

}  // namespace

NavigationData readRinexNavText(const std::string& text, const std::string& name, WarningLog* warnings) {
  return NavParser(text, name, warnings).parse();
}

NavigationData readRinexNav(const std::string& path, WarningLog* warnings) {
  // Plain, gzip or compress (rinex_input.h).
  return readRinexNavText(readRinexText(path), path, warnings);
}

NavigationData readRinexNavFiles(const std::vector<std::string>& paths, WarningLog* warnings) {
  NavigationData all;
  for (const auto& path : paths) all.merge(readRinexNav(path, warnings));
  return all;
}

void NavigationData::merge(const NavigationData& other) {
  if (version == 0) version = other.version;
  auto& io = ionosphere;
  const auto& oi = other.ionosphere;
  if (!io.hasGpsKlobuchar && oi.hasGpsKlobuchar) io.gpsAlpha = oi.gpsAlpha, io.gpsBeta = oi.gpsBeta, io.hasGpsKlobuchar = true;
  if (!io.hasGalileoNequick && oi.hasGalileoNequick) io.galileoAi = oi.galileoAi, io.hasGalileoNequick = true;
  if (!io.hasBeidouKlobuchar && oi.hasBeidouKlobuchar)
    io.beidouAlpha = oi.beidouAlpha, io.beidouBeta = oi.beidouBeta, io.hasBeidouKlobuchar = true;
  if (!io.hasQzssKlobuchar && oi.hasQzssKlobuchar) io.qzssAlpha = oi.qzssAlpha, io.qzssBeta = oi.qzssBeta, io.hasQzssKlobuchar = true;
  for (const auto& c : other.timeCorrections) {
    const bool have = std::any_of(timeCorrections.begin(), timeCorrections.end(),
                                  [&](const TimeSystemCorrection& t) { return t.type == c.type; });
    if (!have) timeCorrections.push_back(c);
  }
  if (leapSeconds == 0) leapSeconds = other.leapSeconds;
  kepler.insert(kepler.end(), other.kepler.begin(), other.kepler.end());
  glonass.insert(glonass.end(), other.glonass.begin(), other.glonass.end());
  skippedRecords += other.skippedRecords;
}

}  // namespace slipguard::gnss
