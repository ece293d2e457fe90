#pragma once
// The Niell (1996) wet mapping function: how much longer than at zenith the wet tropospheric
// delay is along a line of sight of elevation e (A. E. Niell, "Global mapping functions for the
// atmosphere delay at radio wavelengths", J. Geophys. Res. 101(B2), 3227-3246, 1996, Table 3):
//
//   m_w(e) = (1 + a / (1 + b / (1 + c))) / (sin e + a / (sin e + b / (sin e + c))),
//
// a, b, c interpolated linearly in |latitude| between the table's 15, 30, 45, 60, 75 degrees
// (held constant outside). The wet function has no seasonal or height term.
namespace slipguard::gnss {

/// m_w at `elevation` (rad, > 0) for a receiver at geodetic `latitude` (rad). Returns 0 for an
/// elevation <= 0.
double niellWetMapping(double elevation, double latitude);

}  // namespace slipguard::gnss
