#pragma once
// RTKLIB solution files (.pos): the writer produces what rnx2rtkp writes with
// out-solformat=llh (or xyz), so RTKLIB's tools (rtkplot, pos2kml) read our output; the reader
// takes rnx2rtkp/RTKPOST output in either form (lat/lon/height or ECEF; GPST calendar or
// week/seconds time; UTC time too) for `slipguard evaluate` and comparisons.
#include "slipguard/core/time.h"

#include <Eigen/Core>

#include <iosfwd>
#include <string>
#include <vector>

namespace slipguard::io {

/// One solution epoch. Standard deviations follow RTKLIB: sdn/sde/sdu are the square roots of
/// the ENU variances; sdne/sdeu/sdun are sign(cov) * sqrt(|cov|) of the covariances.
struct PosRecord {
  GpsTime time;
  Eigen::Vector3d ecef = Eigen::Vector3d::Zero();  // m
  int quality = 5;     // 1 fix, 2 float, 3 sbas, 4 dgps, 5 single, 6 ppp
  int satellites = 0;
  double sdn = 0, sde = 0, sdu = 0, sdne = 0, sdeu = 0, sdun = 0;  // m (ENU, or x/y/z for ECEF files)
  double age = 0, ratio = 0;
};

enum class PosFormat { LatLonHeight, Ecef };

/// Fills the sd fields of `record` from a 3x3 ENU position covariance (rows e, n, u).
void setPosCovariance(PosRecord& record, const Eigen::Matrix3d& covariance);
/// Fills them for a file of `format`: from the ENU covariance for LatLonHeight, from the ECEF
/// one (rows x, y, z) for Ecef, whose columns are sdx sdy sdz sdxy sdyz sdzx (RTKLIB outecef()).
void setPosCovariance(PosRecord& record, const Eigen::Matrix3d& covariance, PosFormat format);

/// The pieces of writePos, for a file written one epoch at a time (the window mode).
void writePosHeader(std::ostream& out, PosFormat format, const std::vector<std::string>& headerLines);
void writePosRecord(std::ostream& out, const PosRecord& record, PosFormat format);

/// Writes a .pos file: `%` header lines (`headerLines` each prefixed by "% "), the column line,
/// then one row per record; GPST `yyyy/mm/dd hh:mm:ss.sss`.
void writePos(std::ostream& out, const std::vector<PosRecord>& records, PosFormat format,
              const std::vector<std::string>& headerLines);
/// The same through AtomicFile (written to a temporary file, renamed on success).
void writePosFile(const std::string& path, const std::vector<PosRecord>& records, PosFormat format,
                  const std::vector<std::string>& headerLines);

/// Reads an RTKLIB .pos file. Throws slipguard::Error with file and line for a row that does
/// not parse or a file without any solution row.
std::vector<PosRecord> readPosFile(const std::string& path);
std::vector<PosRecord> readPos(std::istream& in, const std::string& name);

}  // namespace slipguard::io
