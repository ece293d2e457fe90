#pragma once
// Reads a solve's states.csv into rows of named numbers, and scores its attitude against truth.
#include "slipguard/core/frames.h"
#include "slipguard/core/rotations.h"
#include "slipguard/io/truth_file.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace slipguard::test {

using StateRow = std::map<std::string, double>;  // gpst as seconds since the GPS epoch

inline std::vector<StateRow> readStatesCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> names;
  std::vector<StateRow> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
    return out;
  };
  if (std::getline(in, line)) names = split(line);
  while (std::getline(in, line)) {
    const auto fields = split(line);
    StateRow r;
    for (std::size_t i = 0; i < fields.size() && i < names.size(); ++i) r[names[i]] = std::stod(fields[i]);
    rows.push_back(r);
  }
  return rows;
}

inline Eigen::Quaterniond attitudeOf(const StateRow& r) {
  return Eigen::Quaterniond(r.at("qw"), r.at("qx"), r.at("qy"), r.at("qz")).normalized();
}

/// Attitude error (estimate against truth) as a rotation about the local east, north and up
/// axes, in degrees: the first two are the tilt (roll/pitch) errors, the third the heading error.
inline Eigen::Vector3d attitudeErrorEnuDeg(const Eigen::Quaterniond& estimate, const io::TruthRecord& truth) {
  const Geodetic g = ecefToGeodetic(truth.position);
  const Eigen::Matrix3d R = rotationEcefToEnu(g.lat, g.lon);
  const Eigen::Matrix3d E = R * estimate.toRotationMatrix() * truth.q_eb.toRotationMatrix().transpose() * R.transpose();
  return so3Log(E) * (180.0 / M_PI);
}

/// The truth row at exactly time t (10 Hz truth, whole-second epochs), or nullptr.
inline const io::TruthRecord* truthAt(const std::vector<io::TruthRecord>& truth, double t) {
  for (const auto& r : truth)
    if (std::abs(r.time.toSeconds() - t) < 1e-3) return &r;
  return nullptr;
}

}  // namespace slipguard::test
