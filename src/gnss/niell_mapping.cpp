#include "slipguard/gnss/niell_mapping.h"

#include "slipguard/core/constants.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace slipguard::gnss {
namespace {

// Niell (1996), Table 3, wet coefficients at latitudes 15, 30, 45, 60, 75 degrees.
constexpr std::array<double, 5> kLatitudeDeg = {15.0, 30.0, 45.0, 60.0, 75.0};
constexpr std::array<double, 5> kA = {5.8021897e-4, 5.6794847e-4, 5.8118017e-4, 5.9727542e-4, 6.1641693e-4};
constexpr std::array<double, 5> kB = {1.4275268e-3, 1.5138625e-3, 1.4572752e-3, 1.5007428e-3, 1.7599082e-3};
constexpr std::array<double, 5> kC = {4.3472961e-2, 4.6729510e-2, 4.3908931e-2, 4.4626982e-2, 5.4736038e-2};

double interpolate(const std::array<double, 5>& y, double latDeg) {
  if (latDeg <= kLatitudeDeg.front()) return y.front();
  if (latDeg >= kLatitudeDeg.back()) return y.back();
  std::size_t i = 0;
  while (latDeg > kLatitudeDeg[i + 1]) ++i;
  const double u = (latDeg - kLatitudeDeg[i]) / (kLatitudeDeg[i + 1] - kLatitudeDeg[i]);
  return y[i] + u * (y[i + 1] - y[i]);
}

}  // namespace

double niellWetMapping(double elevation, double latitude) {
  if (!(elevation > 0.0)) return 0.0;
  const double latDeg = std::abs(latitude) * constants::kRadToDeg;
  const double a = interpolate(kA, latDeg), b = interpolate(kB, latDeg), c = interpolate(kC, latDeg);
  const double s = std::sin(elevation);
  return (1.0 + a / (1.0 + b / (1.0 + c))) / (s + a / (s + b / (s + c)));
}

}  // namespace slipguard::gnss
