#pragma once
// `slipguard export`: a solution (.pos records) as KML for Google Earth, GPX track points or NMEA
// 0183 GGA + RMC sentences. Times are UTC in all three (GPST less the leap seconds in force);
// heights are the ellipsoidal heights of the .pos (no geoid model: GGA says altitude = h with a
// geoid separation of 0, so altitude + separation is exact).
//   KML  one Placemark per epoch, its icon coloured by solution status as RTKLIB's pos2kml does
//        (1 fix green, 2 float orange, 3 SBAS magenta, 4 DGPS yellow, 5 single red, 6 PPP
//        white), a white track line through all epochs, coordinates to 1e-9 deg and 1 mm.
//   GPX  1.1, one track segment; <fix> "dgps" for fix/float/SBAS/DGPS, "3d" for single/PPP;
//        <sat> the satellite count; 1e-9 deg, 1 mm.
//   NMEA GGA (quality 4 fix, 5 float, 2 SBAS/DGPS, 1 single/PPP) and RMC (mode R, F, D, A; speed
//        and course from the neighbouring epochs) per epoch, talker GP, with checksums;
//        latitude/longitude to 1e-7 arc minutes, altitude to 1 mm.
#include "slipguard/io/pos_file.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace slipguard::io {

enum class ExportFormat { Kml, Gpx, Nmea };

void writeKml(std::ostream& out, const std::vector<PosRecord>& records, const std::string& name);
void writeGpx(std::ostream& out, const std::vector<PosRecord>& records, const std::string& name);
void writeNmea(std::ostream& out, const std::vector<PosRecord>& records);
/// One epoch's GGA + RMC; speed and course from `neighbour` (the epoch before or after; none: empty).
void writeNmeaEpoch(std::ostream& out, const PosRecord& record, const PosRecord* neighbour);

/// The two hex digits of an NMEA checksum: XOR of the characters between '$' and '*'.
std::string nmeaChecksum(const std::string& body);
/// "$" + body + "*" + checksum.
std::string nmeaSentence(const std::string& body);

/// KML icon colour (aabbggrr) and the status name of a .pos quality flag Q (1..6).
std::string kmlColour(int quality);
std::string qualityName(int quality);

/// Reads `posPath` and writes `outPath` in `format` (atomically); returns the epochs written.
std::size_t exportSolutionFile(const std::string& posPath, const std::string& outPath, ExportFormat format);

}  // namespace slipguard::io
