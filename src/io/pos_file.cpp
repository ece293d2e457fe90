// RTKLIB .pos writer and reader (format of RTKLIB 2.4.3 outsol()/outpos(), solution.c).
#include "slipguard/io/pos_file.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/atomic_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace slipguard::io {

namespace {

double signedRoot(double c) { return c < 0 ? -std::sqrt(-c) : std::sqrt(c); }

bool parseNumber(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(v);
}

}  // namespace

void setPosCovariance(PosRecord& r, const Eigen::Matrix3d& c) {
  r.sdn = std::sqrt(std::max(0.0, c(1, 1)));
  r.sde = std::sqrt(std::max(0.0, c(0, 0)));
  r.sdu = std::sqrt(std::max(0.0, c(2, 2)));
  r.sdne = signedRoot(c(0, 1));
  r.sdeu = signedRoot(c(0, 2));
  r.sdun = signedRoot(c(1, 2));
}

void setPosCovariance(PosRecord& r, const Eigen::Matrix3d& c, PosFormat format) {
  if (format == PosFormat::LatLonHeight) {
    setPosCovariance(r, c);
    return;
  }
  r.sdn = std::sqrt(std::max(0.0, c(0, 0)));  // the slots of sdx, sdy, sdz, sdxy, sdyz, sdzx
  r.sde = std::sqrt(std::max(0.0, c(1, 1)));
  r.sdu = std::sqrt(std::max(0.0, c(2, 2)));
  r.sdne = signedRoot(c(0, 1));
  r.sdeu = signedRoot(c(1, 2));
  r.sdun = signedRoot(c(2, 0));
}

void writePosHeader(std::ostream& out, PosFormat format, const std::vector<std::string>& headerLines) {
  for (const auto& line : headerLines) out << "% " << line << "\n";
  out << "%\n";
  if (format == PosFormat::LatLonHeight) {
    out << "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,7:dr,ns=# of satellites)\n";
    out << "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   sdu(m)"
           "  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";
  } else {
    out << "% (x/y/z-ecef=WGS84,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,7:dr,ns=# of satellites)\n";
    out << "%  GPST                      x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns   sdx(m)   sdy(m)   sdz(m)"
           "  sdxy(m)  sdyz(m)  sdzx(m) age(s)  ratio\n";
  }
}

void writePosRecord(std::ostream& out, const PosRecord& r, PosFormat format) {
  char buf[256];
  const std::string t = r.time.toCalendarString(3);
  if (format == PosFormat::LatLonHeight) {
    const Geodetic g = ecefToGeodetic(r.ecef);
    std::snprintf(buf, sizeof buf, "%s %14.9f %14.9f %10.4f %3d %3d %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %6.2f %6.1f\n",
                  t.c_str(), g.lat * constants::kRadToDeg, g.lon * constants::kRadToDeg, g.h, r.quality, r.satellites,
                  r.sdn, r.sde, r.sdu, r.sdne, r.sdeu, r.sdun, r.age, r.ratio);
  } else {
    std::snprintf(buf, sizeof buf, "%s %14.4f %14.4f %14.4f %3d %3d %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %6.2f %6.1f\n",
                  t.c_str(), r.ecef.x(), r.ecef.y(), r.ecef.z(), r.quality, r.satellites, r.sdn, r.sde, r.sdu, r.sdne,
                  r.sdeu, r.sdun, r.age, r.ratio);
  }
  out << buf;
}

void writePos(std::ostream& out, const std::vector<PosRecord>& records, PosFormat format,
              const std::vector<std::string>& headerLines) {
  writePosHeader(out, format, headerLines);
  for (const auto& r : records) writePosRecord(out, r, format);
}

void writePosFile(const std::string& path, const std::vector<PosRecord>& records, PosFormat format,
                  const std::vector<std::string>& headerLines) {
  AtomicFile file(path);
  writePos(file.stream(), records, format, headerLines);
  file.commit();
}

std::vector<PosRecord> readPos(std::istream& in, const std::string& name) {
  std::vector<PosRecord> records;
  std::string line;
  long lineNumber = 0;
  bool utc = false, ecefHeader = false;
  while (std::getline(in, line)) {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '%') {
      if (line.find("x-ecef") != std::string::npos) ecefHeader = true;
      // The column line names the time system: GPST (default) or UTC.
      if (line.find("UTC ") != std::string::npos && line.find("latitude") != std::string::npos) utc = true;
      if (line.find("UTC ") != std::string::npos && line.find("x-ecef") != std::string::npos) utc = true;
      continue;
    }
    std::istringstream ss(line);
    std::vector<std::string> f;
    for (std::string tok; ss >> tok;) f.push_back(tok);
    if (f.size() < 7) throw Error("expected time, three coordinates, Q and ns in .pos row", name, lineNumber);
    PosRecord r;
    std::size_t k = 0;
    if (f[0].find('/') != std::string::npos) {
      int y, mo, d, h, mi;
      double s;
      if (std::sscanf(f[0].c_str(), "%d/%d/%d", &y, &mo, &d) != 3 || std::sscanf(f[1].c_str(), "%d:%d:%lf", &h, &mi, &s) != 3 ||
          mo < 1 || mo > 12 || d < 1 || d > 31 || h < 0 || h > 23 || mi < 0 || mi > 59 || s < 0 || s >= 61)
        throw Error("garbled time '" + f[0] + " " + f[1] + "' in .pos row", name, lineNumber);
      const CalendarTime c{y, mo, d, h, mi, s};
      r.time = utc ? GpsTime::fromUtc(c) : GpsTime::fromCalendar(c);
    } else {
      double week, tow;
      if (!parseNumber(f[0], week) || !parseNumber(f[1], tow) || week < 0 || tow < 0 || tow >= 604800)
        throw Error("garbled time '" + f[0] + " " + f[1] + "' in .pos row", name, lineNumber);
      r.time = GpsTime::fromWeekSow(static_cast<int>(week), tow);
    }
    k = 2;
    double v[3], q, ns;
    for (int i = 0; i < 3; ++i)
      if (!parseNumber(f[k + i], v[i])) throw Error("garbled coordinate '" + f[k + i] + "' in .pos row", name, lineNumber);
    if (!parseNumber(f[k + 3], q) || !parseNumber(f[k + 4], ns))
      throw Error("garbled Q or ns in .pos row", name, lineNumber);
    const bool ecef = ecefHeader || std::fabs(v[0]) > 1000.0;
    if (ecef) r.ecef = Eigen::Vector3d(v[0], v[1], v[2]);
    else {
      if (std::fabs(v[0]) > 90.0 || std::fabs(v[1]) > 360.0)
        throw Error("latitude/longitude out of range in .pos row", name, lineNumber);
      r.ecef = geodeticToEcef({v[0] * constants::kDegToRad, v[1] * constants::kDegToRad, v[2]});
    }
    r.quality = static_cast<int>(q);
    r.satellites = static_cast<int>(ns);
    double* extra[] = {&r.sdn, &r.sde, &r.sdu, &r.sdne, &r.sdeu, &r.sdun, &r.age, &r.ratio};
    for (std::size_t i = 0; i < 8 && k + 5 + i < f.size(); ++i)
      if (!parseNumber(f[k + 5 + i], *extra[i]))
        throw Error("garbled number '" + f[k + 5 + i] + "' in .pos row", name, lineNumber);
    records.push_back(r);
  }
  if (records.empty()) throw Error("no solution rows in .pos file", name, lineNumber);
  return records;
}

std::vector<PosRecord> readPosFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open .pos file", path, 0);
  return readPos(in, path);
}

}  // namespace slipguard::io
