#include "slipguard/core/frames.h"

#include "slipguard/core/constants.h"

#include <GeographicLib/Geocentric.hpp>

#include <algorithm>
#include <cmath>

namespace slipguard {

Eigen::Vector3d geodeticToEcef(const Geodetic& llh) {
  Eigen::Vector3d x;
  GeographicLib::Geocentric::WGS84().Forward(llh.lat * constants::kRadToDeg, llh.lon * constants::kRadToDeg,
                                             llh.h, x.x(), x.y(), x.z());
  return x;
}

Geodetic ecefToGeodetic(const Eigen::Vector3d& ecef) {
  double latDeg = 0, lonDeg = 0, h = 0;
  GeographicLib::Geocentric::WGS84().Reverse(ecef.x(), ecef.y(), ecef.z(), latDeg, lonDeg, h);
  return {latDeg * constants::kDegToRad, lonDeg * constants::kDegToRad, h};
}

Eigen::Matrix3d rotationEcefToEnu(double lat, double lon) {
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  Eigen::Matrix3d r;
  r << -so, co, 0.0,              // east
      -sl * co, -sl * so, cl,     // north
      cl * co, cl * so, sl;       // up
  return r;
}

Eigen::Vector3d ecefToEnu(const Eigen::Vector3d& ecef, const Eigen::Vector3d& origin) {
  const Geodetic o = ecefToGeodetic(origin);
  return rotationEcefToEnu(o.lat, o.lon) * (ecef - origin);
}

Eigen::Vector3d enuToEcef(const Eigen::Vector3d& enu, const Eigen::Vector3d& origin) {
  const Geodetic o = ecefToGeodetic(origin);
  return origin + rotationEcefToEnu(o.lat, o.lon).transpose() * enu;
}

AzimuthElevation azimuthElevation(const Eigen::Vector3d& receiver, const Eigen::Vector3d& target) {
  const Geodetic o = ecefToGeodetic(receiver);
  const Eigen::Vector3d e = rotationEcefToEnu(o.lat, o.lon) * (target - receiver).normalized();
  AzimuthElevation ae;
  ae.azimuth = std::atan2(e.x(), e.y());
  if (ae.azimuth < 0) ae.azimuth += 2.0 * constants::kPi;
  ae.elevation = std::asin(std::clamp(e.z(), -1.0, 1.0));
  return ae;
}

LevelAttitude levelAttitude(const Eigen::Matrix3d& C_ecef_body, double lat, double lon) {
  const Eigen::Matrix3d C = rotationEcefToEnu(lat, lon) * C_ecef_body;  // body -> ENU
  LevelAttitude a;
  a.pitch = std::asin(std::clamp(C(2, 0), -1.0, 1.0));
  a.roll = std::atan2(C(2, 1), C(2, 2));
  const double yawFromEast = std::atan2(C(1, 0), C(0, 0));
  a.heading = std::fmod(M_PI / 2.0 - yawFromEast + 4.0 * M_PI, 2.0 * M_PI);
  return a;
}

}  // namespace slipguard
