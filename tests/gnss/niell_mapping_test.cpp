// The Niell wet mapping function against the published value (Le Mans, 48 deg N, 5 deg
// elevation: 10.75, Mercier & Perosanz, "Mesures GNSS, resolution des ambiguites", as quoted by
// Orekit's NiellMappingFunctionModelTest), 1 at zenith, below 1/sin(e) at low elevations (the
// Earth's curvature) and close to it high up, 0 at or below the horizon.
#include "slipguard/gnss/niell_mapping.h"

#include "slipguard/core/constants.h"

#include <gtest/gtest.h>

#include <cmath>

namespace slipguard::gnss {
namespace {

constexpr double kDeg = constants::kPi / 180.0;

TEST(NiellWetMapping, PublishedValueAtFiveDegrees) {
  EXPECT_NEAR(niellWetMapping(5.0 * kDeg, 48.0 * kDeg), 10.75, 0.01);
  EXPECT_NEAR(niellWetMapping(5.0 * kDeg, -48.0 * kDeg), 10.75, 0.01);  // |latitude|
}

TEST(NiellWetMapping, ShapeAgainstOneOverSine) {
  EXPECT_NEAR(niellWetMapping(90.0 * kDeg, 35.0 * kDeg), 1.0, 1e-12);
  EXPECT_NEAR(niellWetMapping(30.0 * kDeg, 35.0 * kDeg), 2.0, 0.005);
  double last = 1e9;
  for (double e = 3.0; e < 90.0; e += 3.0) {
    const double m = niellWetMapping(e * kDeg, 35.0 * kDeg);
    EXPECT_LT(m, last);
    EXPECT_LE(m, 1.0 / std::sin(e * kDeg) + 1e-12);
    last = m;
  }
  EXPECT_EQ(niellWetMapping(0.0, 35.0 * kDeg), 0.0);
  EXPECT_EQ(niellWetMapping(-0.1, 35.0 * kDeg), 0.0);
}

}  // namespace
}  // namespace slipguard::gnss
