#include "slipguard/io/solution_export.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>

namespace slipguard::io {
namespace {

using constants::kRadToDeg;

// UTC calendar time rounded to the millisecond (so 59.9996 s never prints as 60.000).
CalendarTime utcMillis(const GpsTime& t) {
  const GpsTime utc = t - static_cast<double>(gpsMinusUtcSeconds(t));
  const GpsTime rounded(utc.wholeSeconds(), std::round(utc.fraction() * 1000.0) / 1000.0);
  return rounded.toCalendar();
}

std::string isoUtc(const GpsTime& t) {
  const CalendarTime c = utcMillis(t);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%06.3fZ", c.year, c.month, c.day, c.hour, c.minute, c.second);
  return buf;
}

std::string xmlEscape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&': r += "&amp;"; break;
      case '<': r += "&lt;"; break;
      case '>': r += "&gt;"; break;
      case '"': r += "&quot;"; break;
      case '\'': r += "&apos;"; break;
      default: r += c;
    }
  }
  return r;
}

std::string format(const char* fmt, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

int clampQuality(int q) { return q >= 1 && q <= 6 ? q : 5; }

// "ddmm.mmmmmmm" / "dddmm.mmmmmmm" and the hemisphere letter.
std::string nmeaAngle(double deg, int degreeDigits, char positive, char negative, char& hemisphere) {
  hemisphere = deg < 0 ? negative : positive;
  const double a = std::fabs(deg);
  long long units = std::llround(a * 60.0 * 1e7);  // 1e-7 arc minutes
  const long long degrees = units / (60LL * 10000000LL);
  units -= degrees * 60LL * 10000000LL;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%0*lld%02lld.%07lld", degreeDigits, degrees, units / 10000000LL, units % 10000000LL);
  return buf;
}

}  // namespace

std::string kmlColour(int quality) {
  switch (clampQuality(quality)) {
    case 1: return "ff008800";  // fix: green
    case 2: return "ff00aaff";  // float: orange
    case 3: return "ffff00ff";  // SBAS: magenta
    case 4: return "ff00ffff";  // DGPS: yellow
    case 6: return "ffffffff";  // PPP: white
    default: return "ff0000ff";  // single: red
  }
}

std::string qualityName(int quality) {
  static const char* names[] = {"", "fix", "float", "SBAS", "DGPS", "single", "PPP"};
  return names[clampQuality(quality)];
}

void writeKml(std::ostream& out, const std::vector<PosRecord>& records, const std::string& name) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n<name>" << xmlEscape(name) << "</name>\n";
  for (int q = 1; q <= 6; ++q) {
    out << "<Style id=\"Q" << q << "\"><IconStyle><color>" << kmlColour(q) << "</color><scale>0.3</scale>"
        << "<Icon><href>http://maps.google.com/mapfiles/kml/shapes/shaded_dot.png</href></Icon></IconStyle>"
        << "<LabelStyle><scale>0</scale></LabelStyle></Style>\n";
  }
  out << "<Style id=\"track\"><LineStyle><color>ffffffff</color><width>1</width></LineStyle></Style>\n";
  std::vector<Geodetic> llh;
  llh.reserve(records.size());
  for (const PosRecord& r : records) llh.push_back(ecefToGeodetic(r.ecef));
  out << "<Placemark><name>track</name><styleUrl>#track</styleUrl><LineString><coordinates>\n";
  for (const Geodetic& g : llh) out << format("%.9f,%.9f,%.3f\n", g.lon * kRadToDeg, g.lat * kRadToDeg, g.h);
  out << "</coordinates></LineString></Placemark>\n<Folder><name>epochs</name>\n";
  for (std::size_t i = 0; i < records.size(); ++i) {
    const PosRecord& r = records[i];
    const int q = clampQuality(r.quality);
    char desc[256];
    std::snprintf(desc, sizeof desc, "GPST %s, Q=%d (%s), ns=%d, sd n/e/u %.4f/%.4f/%.4f m, ratio %.1f",
                  r.time.toCalendarString(3).c_str(), q, qualityName(q).c_str(), r.satellites, r.sdn, r.sde, r.sdu,
                  r.ratio);
    out << "<Placemark><name>" << isoUtc(r.time) << "</name><description>" << xmlEscape(desc)
        << "</description><TimeStamp><when>" << isoUtc(r.time) << "</when></TimeStamp><styleUrl>#Q" << q
        << "</styleUrl><Point><coordinates>"
        << format("%.9f,%.9f,%.3f", llh[i].lon * kRadToDeg, llh[i].lat * kRadToDeg, llh[i].h)
        << "</coordinates></Point></Placemark>\n";
  }
  out << "</Folder>\n</Document>\n</kml>\n";
}

void writeGpx(std::ostream& out, const std::vector<PosRecord>& records, const std::string& name) {
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<gpx version=\"1.1\" creator=\"slipguard " << SLIPGUARD_VERSION
      << "\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n<trk><name>" << xmlEscape(name) << "</name><trkseg>\n";
  for (const PosRecord& r : records) {
    const Geodetic g = ecefToGeodetic(r.ecef);
    const int q = clampQuality(r.quality);
    out << "<trkpt " << format("lat=\"%.9f\" lon=\"%.9f\"", g.lat * kRadToDeg, g.lon * kRadToDeg, 0)
        << "><ele>" << format("%.3f", g.h, 0, 0) << "</ele><time>" << isoUtc(r.time) << "</time><desc>Q=" << q << " "
        << qualityName(q) << "</desc><fix>" << (q <= 4 ? "dgps" : "3d") << "</fix><sat>" << r.satellites
        << "</sat></trkpt>\n";
  }
  out << "</trkseg></trk>\n</gpx>\n";
}

std::string nmeaChecksum(const std::string& body) {
  unsigned char sum = 0;
  for (char c : body) sum ^= static_cast<unsigned char>(c);
  char buf[3];
  std::snprintf(buf, sizeof buf, "%02X", sum);
  return buf;
}

std::string nmeaSentence(const std::string& body) { return "$" + body + "*" + nmeaChecksum(body); }

void writeNmeaEpoch(std::ostream& out, const PosRecord& r, const PosRecord* neighbour) {
  static const int ggaQuality[] = {0, 4, 5, 2, 2, 1, 1};
  static const char rmcMode[] = {'N', 'R', 'F', 'D', 'D', 'A', 'A'};
  const Geodetic g = ecefToGeodetic(r.ecef);
  const int q = clampQuality(r.quality);
  const CalendarTime c = utcMillis(r.time);
  char hms[32], date[16];
  std::snprintf(hms, sizeof hms, "%02d%02d%06.3f", c.hour, c.minute, c.second);
  std::snprintf(date, sizeof date, "%02d%02d%02d", c.day, c.month, c.year % 100);
  char ns = 'N', ew = 'E';
  const std::string lat = nmeaAngle(g.lat * kRadToDeg, 2, 'N', 'S', ns);
  const std::string lon = nmeaAngle(g.lon * kRadToDeg, 3, 'E', 'W', ew);
  char gga[256];
  std::snprintf(gga, sizeof gga, "GPGGA,%s,%s,%c,%s,%c,%d,%02d,,%.3f,M,0.000,M,%s,", hms, lat.c_str(), ns, lon.c_str(),
                ew, ggaQuality[q], std::min(r.satellites, 99), g.h, q <= 2 && r.age > 0 ? format("%.1f", r.age, 0, 0).c_str() : "");
  out << nmeaSentence(gga) << "\r\n";
  // Speed over ground and course between the two epochs (horizontal ENU difference).
  std::string speed, course;
  if (neighbour) {
    const PosRecord& a = neighbour->time < r.time ? *neighbour : r;
    const PosRecord& b = neighbour->time < r.time ? r : *neighbour;
    const double dt = b.time - a.time;
    if (dt > 0) {
      const Eigen::Vector3d enu = ecefToEnu(b.ecef, a.ecef);
      const double knots = std::hypot(enu.x(), enu.y()) / dt * 3600.0 / 1852.0;
      double deg = std::atan2(enu.x(), enu.y()) * kRadToDeg;
      if (deg < 0) deg += 360.0;
      speed = format("%.3f", knots, 0, 0);
      course = format("%.2f", deg, 0, 0);
    }
  }
  char rmc[256];
  std::snprintf(rmc, sizeof rmc, "GPRMC,%s,A,%s,%c,%s,%c,%s,%s,%s,,,%c", hms, lat.c_str(), ns, lon.c_str(), ew,
                speed.c_str(), course.c_str(), date, rmcMode[q]);
  out << nmeaSentence(rmc) << "\r\n";
}

void writeNmea(std::ostream& out, const std::vector<PosRecord>& records) {
  for (std::size_t i = 0; i < records.size(); ++i) {
    // The previous epoch, or for the first the next one.
    const PosRecord* neighbour = records.size() < 2 ? nullptr : i > 0 ? &records[i - 1] : &records[1];
    writeNmeaEpoch(out, records[i], neighbour);
  }
}

std::size_t exportSolutionFile(const std::string& posPath, const std::string& outPath, ExportFormat fmt) {
  const std::vector<PosRecord> records = readPosFile(posPath);
  AtomicFile file(outPath);
  const std::string name = std::filesystem::path(posPath).filename().string();
  switch (fmt) {
    case ExportFormat::Kml: writeKml(file.stream(), records, name); break;
    case ExportFormat::Gpx: writeGpx(file.stream(), records, name); break;
    case ExportFormat::Nmea: writeNmea(file.stream(), records); break;
  }
  file.commit();
  return records.size();
}

}  // namespace slipguard::io
