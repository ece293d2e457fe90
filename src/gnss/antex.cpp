// ANTEX 1.4 reader and the receiver antenna's range correction (see antex.h). Section numbers
// are those of the ANTEX 1.4 description (antex14.txt).
#include "slipguard/gnss/antex.h"

#include "rinex_obs_fields.h"
#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace slipguard::gnss {

using rinex_fields::column;
using rinex_fields::isBlank;
using rinex_fields::Parse;
using rinex_fields::parseDecimal;
using rinex_fields::parseInt;
using rinex_fields::trim;

namespace {

// The record label in columns 61-80 (section 5: every header and antenna record).
std::string label(const std::string& line) {
  return line.size() > 60 ? std::string(trim(column(line, 60, 20))) : std::string();
}

bool isSatelliteCode(const std::string& s) {
  return s.size() == 3 && std::string("GRECJS").find(s[0]) != std::string::npos && std::isdigit(s[1]) &&
         std::isdigit(s[2]);
}

class Parser {
 public:
  Parser(const std::string& text, std::string name) : in_(text), name_(std::move(name)) {}

  std::vector<AntexAntenna> run() {
    readHeader();
    std::vector<AntexAntenna> antennas;
    while (next()) {
      if (isBlank(line_)) continue;
      if (label(line_) != "START OF ANTENNA") fail("expected START OF ANTENNA, found '" + std::string(trim(line_)) + "'");
      antennas.push_back(readAntenna());
    }
    return antennas;
  }

 private:
  std::istringstream in_;
  std::string name_, line_;
  long lineNumber_ = 0;

  [[noreturn]] void fail(const std::string& message) const { throw Error(message, name_, lineNumber_); }

  bool next() {
    if (!std::getline(in_, line_)) return false;
    ++lineNumber_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    return true;
  }

  double number(std::size_t start, std::size_t width, const char* what) const {
    double v = 0;
    const Parse p = parseDecimal(column(line_, start, width), v);
    if (p == Parse::Bad) fail(std::string("cannot parse ") + what + " '" + std::string(column(line_, start, width)) + "'");
    if (p == Parse::Blank) fail(std::string("missing ") + what);
    return v;
  }

  // Section 5, header: ANTEX VERSION / SYST first, END OF HEADER last.
  void readHeader() {
    if (!next()) throw Error("empty file: expected an ANTEX header", name_, 1);
    if (label(line_) != "ANTEX VERSION / SYST") fail("expected 'ANTEX VERSION / SYST' on the first line");
    const double version = number(0, 8, "the ANTEX version");
    if (version < 1.3 || version >= 2.0) fail("unsupported ANTEX version " + std::to_string(version) + " (reads 1.3 and 1.4)");
    while (label(line_) != "END OF HEADER")
      if (!next()) fail("the header has no END OF HEADER line (file ends in the header)");
  }

  // Section 5, antenna records: START OF ANTENNA has been read.
  AntexAntenna readAntenna() {
    AntexAntenna a;
    a.line = lineNumber_;
    bool haveType = false;
    long declaredFrequencies = -1;
    for (;;) {
      if (!next()) fail("the antenna block starting at line " + std::to_string(a.line) + " is truncated (no END OF ANTENNA)");
      const std::string lab = label(line_);
      if (lab == "END OF ANTENNA") break;
      if (lab == "START OF ANTENNA")
        fail("START OF ANTENNA inside the block starting at line " + std::to_string(a.line) + " (no END OF ANTENNA)");
      if (lab == "TYPE / SERIAL NO") {
        // A20 antenna type (IGS: 16 characters type + 4 radome), A20 serial or satellite code.
        a.type = std::string(trim(column(line_, 0, 16)));
        a.radome = std::string(trim(column(line_, 16, 4)));
        a.serial = std::string(trim(column(line_, 20, 20)));
        a.satellite = isSatelliteCode(a.serial);
        if (a.radome.empty()) a.radome = "NONE";
        if (a.type.empty()) fail("blank antenna type");
        haveType = true;
      } else if (lab == "DAZI") {
        a.dAzimuthDeg = number(2, 6, "DAZI");
        if (a.dAzimuthDeg < 0 || a.dAzimuthDeg > 360) fail("DAZI out of range");
      } else if (lab == "ZEN1 / ZEN2 / DZEN") {
        a.zen1Deg = number(2, 6, "ZEN1");
        a.zen2Deg = number(8, 6, "ZEN2");
        a.dZenDeg = number(14, 6, "DZEN");
        if (a.dZenDeg <= 0 || a.zen2Deg < a.zen1Deg) fail("ZEN1 / ZEN2 / DZEN inconsistent");
      } else if (lab == "# OF FREQUENCIES") {
        if (parseInt(column(line_, 0, 6), declaredFrequencies) != Parse::Ok || declaredFrequencies < 0)
          fail("cannot parse # OF FREQUENCIES");
      } else if (lab == "START OF FREQUENCY") {
        if (!haveType) fail("START OF FREQUENCY before TYPE / SERIAL NO");
        a.frequencies.push_back(readFrequency(a));
      } else if (lab == "START OF FREQ RMS") {
        skipUntil("END OF FREQ RMS", a.line);
      }
      // METH / BY / # / DATE, SINEX CODE, VALID FROM / UNTIL, COMMENT: not needed.
    }
    if (!haveType) fail("the antenna block starting at line " + std::to_string(a.line) + " has no TYPE / SERIAL NO");
    if (declaredFrequencies >= 0 && declaredFrequencies != static_cast<long>(a.frequencies.size()))
      fail("the antenna block starting at line " + std::to_string(a.line) + " declares " +
           std::to_string(declaredFrequencies) + " frequencies and has " + std::to_string(a.frequencies.size()));
    return a;
  }

  void skipUntil(const std::string& end, long blockLine) {
    for (;;) {
      if (!next()) fail("the antenna block starting at line " + std::to_string(blockLine) + " is truncated (no " + end + ")");
      const std::string lab = label(line_);
      if (lab == end) return;
      if (lab == "END OF ANTENNA" || lab == "START OF ANTENNA") fail("no " + end + " before " + lab);
    }
  }

  std::size_t zenithCount(const AntexAntenna& a) const {
    return static_cast<std::size_t>(std::lround((a.zen2Deg - a.zen1Deg) / a.dZenDeg)) + 1;
  }

  // A PCV row (section 5, "NOAZI" or an azimuth in F8.1, then mF8.2 in mm): the values in m.
  std::vector<double> pcvRow(const AntexAntenna& a) const {
    const std::size_t n = zenithCount(a);
    std::vector<double> row(n);
    for (std::size_t i = 0; i < n; ++i) row[i] = number(8 + 8 * i, 8, "a PCV value (mm)") * 1e-3;
    if (!isBlank(column(line_, 8 + 8 * n, std::string::npos)))
      fail("more PCV values than ZEN1 / ZEN2 / DZEN give (" + std::to_string(n) + ")");
    return row;
  }

  // Section 5, START OF FREQUENCY (3X, A1, I2) ... END OF FREQUENCY.
  AntexFrequency readFrequency(const AntexAntenna& a) {
    AntexFrequency f;
    f.code = std::string(trim(column(line_, 3, 3)));
    if (f.code.size() != 3 || !isSatelliteCode(f.code)) fail("bad frequency code '" + f.code + "'");
    const long start = lineNumber_;
    bool havePco = false, haveNoAzi = false;
    for (;;) {
      if (!next()) fail("frequency " + f.code + " starting at line " + std::to_string(start) + " is truncated");
      const std::string lab = label(line_);
      if (lab == "END OF FREQUENCY") break;
      if (lab == "START OF ANTENNA" || lab == "END OF ANTENNA" || lab == "START OF FREQUENCY")
        fail("frequency " + f.code + " starting at line " + std::to_string(start) + " has no END OF FREQUENCY");
      if (lab == "NORTH / EAST / UP") {
        for (int i = 0; i < 3; ++i) f.pcoNeu[i] = number(10 * i, 10, "the phase-centre offset (mm)") * 1e-3;
        havePco = true;
      } else if (trim(column(line_, 0, 8)) == "NOAZI") {
        f.noAzimuth = pcvRow(a);
        haveNoAzi = true;
      } else if (!isBlank(line_)) {
        if (a.dAzimuthDeg <= 0) fail("an azimuth row in an antenna with DAZI = 0");
        const double azimuth = number(0, 8, "the azimuth of a PCV row");
        const double expected = a.dAzimuthDeg * static_cast<double>(f.byAzimuth.size());
        if (std::abs(azimuth - expected) > 1e-6)
          fail("PCV row at azimuth " + std::to_string(azimuth) + " where " + std::to_string(expected) + " was due");
        f.byAzimuth.push_back(pcvRow(a));
      }
    }
    if (!havePco) fail("frequency " + f.code + " has no NORTH / EAST / UP");
    if (!haveNoAzi) fail("frequency " + f.code + " has no NOAZI row");
    if (a.dAzimuthDeg > 0) {
      const std::size_t rows = static_cast<std::size_t>(std::lround(360.0 / a.dAzimuthDeg)) + 1;
      if (f.byAzimuth.size() != rows)
        fail("frequency " + f.code + " has " + std::to_string(f.byAzimuth.size()) + " azimuth rows where DAZI gives " +
             std::to_string(rows));
    }
    return f;
  }
};

// Linear interpolation of a row over zenith, held at the ends.
double zenithInterpolate(const std::vector<double>& row, const AntexAntenna& a, double zenithDeg) {
  const double x = (zenithDeg - a.zen1Deg) / a.dZenDeg;
  if (x <= 0) return row.front();
  const std::size_t last = row.size() - 1;
  if (x >= static_cast<double>(last)) return row.back();
  const std::size_t i = static_cast<std::size_t>(std::floor(x));
  const double w = x - static_cast<double>(i);
  return (1 - w) * row[i] + w * row[i + 1];
}

}  // namespace

const AntexFrequency* AntexAntenna::find(const std::string& code) const {
  for (const auto& f : frequencies)
    if (f.code == code) return &f;
  return nullptr;
}

double antexPcv(const AntexAntenna& antenna, const AntexFrequency& frequency, double zenithDeg, double azimuthDeg) {
  if (frequency.byAzimuth.empty() || antenna.dAzimuthDeg <= 0)
    return zenithInterpolate(frequency.noAzimuth, antenna, zenithDeg);
  double az = std::fmod(azimuthDeg, 360.0);
  if (az < 0) az += 360.0;
  const double x = az / antenna.dAzimuthDeg;
  const std::size_t i = std::min(static_cast<std::size_t>(std::floor(x)), frequency.byAzimuth.size() - 2);
  const double w = x - static_cast<double>(i);
  return (1 - w) * zenithInterpolate(frequency.byAzimuth[i], antenna, zenithDeg) +
         w * zenithInterpolate(frequency.byAzimuth[i + 1], antenna, zenithDeg);
}

AntexFile AntexFile::read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open the ANTEX file", path);
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

AntexFile AntexFile::parse(const std::string& text, const std::string& name) {
  AntexFile file;
  file.path_ = name;
  file.antennas_ = Parser(text, name).run();
  return file;
}

std::size_t AntexFile::receiverCount() const {
  return static_cast<std::size_t>(std::count_if(antennas_.begin(), antennas_.end(), [](const auto& a) { return !a.satellite; }));
}

std::size_t AntexFile::satelliteCount() const { return antennas_.size() - receiverCount(); }

void splitAntennaName(const std::string& typeAndRadome, std::string& type, std::string& radome) {
  std::istringstream words(typeAndRadome);
  type.clear();
  radome.clear();
  words >> type >> radome;
  if (radome.empty()) radome = "NONE";
}

const AntexAntenna* AntexFile::findReceiver(const std::string& typeAndRadome, WarningLog& warnings) const {
  std::string type, radome;
  splitAntennaName(typeAndRadome, type, radome);
  auto find = [&](const std::string& r) -> const AntexAntenna* {
    for (const auto& a : antennas_)
      if (!a.satellite && a.serial.empty() && a.type == type && a.radome == r) return &a;
    return nullptr;
  };
  if (const auto* exact = find(radome)) return exact;
  if (radome != "NONE") {
    if (const auto* none = find("NONE")) {
      warnings.warn(kWarnAntexRadomeFallback, type + " " + radome + ": radome not in the file; " + type +
                                                  " NONE used", path_);
      return none;
    }
  }
  return nullptr;
}

const AntexFrequency* antexFrequencyFor(const AntexAntenna& antenna, GnssSystem system, char band,
                                        WarningLog& warnings) {
  const std::string own = std::string(1, static_cast<char>(system)) + "0" + band;
  if (const auto* f = antenna.find(own)) return f;
  // Fallback: the GPS frequency nearest in carrier frequency (L1 / L2 / L5).
  const double hz = carrierFrequency(system, std::string("L") + band + "C");
  const AntexFrequency* best = nullptr;
  double bestDistance = 0;
  for (const char gpsBand : {'1', '2', '5'}) {
    const auto* f = antenna.find(std::string("G0") + gpsBand);
    if (!f) continue;
    const double d = std::abs(carrierFrequency(GnssSystem::Gps, std::string("L") + gpsBand + "C") - hz);
    if (!best || d < bestDistance) best = f, bestDistance = d;
  }
  if (!best) return nullptr;
  warnings.warn(kWarnAntexFrequencyFallback,
                antenna.name() + ": no " + own + " in the ANTEX file; " + best->code + " used");
  return best;
}

double receiverRangeCorrection(const AntexAntenna& antenna, const AntexFrequency& frequency,
                               const Eigen::Vector3d& losEnu) {
  const Eigen::Vector3d e = losEnu.normalized();
  // PCO is north, east, up (section 5, NORTH / EAST / UP); e is east, north, up.
  const double pcoAlongLos = frequency.pcoNeu[0] * e.y() + frequency.pcoNeu[1] * e.x() + frequency.pcoNeu[2] * e.z();
  const double zenithDeg = std::acos(std::clamp(e.z(), -1.0, 1.0)) * 180.0 / constants::kPi;
  double azimuthDeg = std::atan2(e.x(), e.y()) * 180.0 / constants::kPi;
  if (azimuthDeg < 0) azimuthDeg += 360.0;
  return -pcoAlongLos + antexPcv(antenna, frequency, zenithDeg, azimuthDeg);
}

}  // namespace slipguard::gnss
