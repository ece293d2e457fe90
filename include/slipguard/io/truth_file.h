#pragma once
// Readers for the truth files of DESIGN.md: truth.csv (antenna position and velocity in ECEF,
// board attitude q_eb) and slips_truth.csv (integer jumps of the rover's carrier phase).
#include "slipguard/core/time.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace slipguard::io {

struct TruthRecord {
  GpsTime time;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // ECEF m, antenna phase centre
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // ECEF m/s
  Eigen::Quaterniond q_eb = Eigen::Quaterniond::Identity();
};

/// Reads truth.csv (`gpst,x,y,z,vx,vy,vz,qw,qx,qy,qz`); rows must be in increasing time.
/// Throws slipguard::Error with file and line on a bad row.
std::vector<TruthRecord> readTruthCsv(const std::string& path);

/// Truth position at `t` by linear interpolation (false outside the covered span or across a
/// gap longer than `maxGap` seconds).
bool interpolateTruth(const std::vector<TruthRecord>& truth, const GpsTime& t, Eigen::Vector3d& position,
                      double maxGap = 1.0);

struct SlipTruth {
  GpsTime time;
  std::string sat;     // "G05"
  std::string signal;  // "L1C"
  long cycles = 0;
  int lli = 0;
  std::string kind;    // "injected" or "reacquisition"
};

/// Reads slips_truth.csv (`gpst,sat,signal,cycles,lli,kind`).
std::vector<SlipTruth> readSlipsTruthCsv(const std::string& path);
/// Writes slips_truth.csv in the given order, through io::AtomicFile (renamed when complete).
void writeSlipsTruthCsv(const std::string& path, const std::vector<SlipTruth>& slips);

}  // namespace slipguard::io
