#pragma once
// ECEF (WGS-84) is the navigation frame; geodetic and ENU appear only at the edges.
// Conversions use GeographicLib::Geocentric (exact, not iterative approximations).
#include <Eigen/Core>

namespace slipguard {

/// Geodetic coordinates: latitude and longitude in radians, ellipsoidal height in metres.
struct Geodetic {
  double lat = 0.0, lon = 0.0, h = 0.0;
};

Eigen::Vector3d geodeticToEcef(const Geodetic& llh);
Geodetic ecefToGeodetic(const Eigen::Vector3d& ecef);

/// Rotation whose rows are the east, north and up unit vectors at (lat, lon): v_enu = R * v_ecef.
Eigen::Matrix3d rotationEcefToEnu(double lat, double lon);

/// Position of `ecef` relative to `origin`, in the ENU frame at `origin`.
Eigen::Vector3d ecefToEnu(const Eigen::Vector3d& ecef, const Eigen::Vector3d& origin);
Eigen::Vector3d enuToEcef(const Eigen::Vector3d& enu, const Eigen::Vector3d& origin);

/// Azimuth (rad, clockwise from north, [0, 2pi)) and elevation (rad) of `target` seen from
/// `receiver`, on the WGS-84 ellipsoid normal.
struct AzimuthElevation {
  double azimuth = 0.0, elevation = 0.0;
};
AzimuthElevation azimuthElevation(const Eigen::Vector3d& receiver, const Eigen::Vector3d& target);

/// Attitude of a body relative to the local level (ENU) at (lat, lon), for people: roll about the
/// body x axis and pitch of the body x axis above the horizontal (rad), heading of the body x
/// axis clockwise from north (rad, [0, 2 pi)); from the ZYX decomposition of C_enu_body, for a
/// body whose z axis points up when level (the board frame of DESIGN.md).
struct LevelAttitude {
  double roll = 0.0, pitch = 0.0, heading = 0.0;
};
LevelAttitude levelAttitude(const Eigen::Matrix3d& C_ecef_body, double lat, double lon);

}  // namespace slipguard
