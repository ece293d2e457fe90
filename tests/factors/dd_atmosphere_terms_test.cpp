// DdAtmosphereTerms: a DD carrier (and code) factor plus ionosphere and wet-delay terms: the
// residual moves by coefficient / sigma per unit of each state, with opposite signs on code and
// carrier for the ionosphere, (f_L1/f)^2 on other frequencies; Jacobians of every block against
// numeric differences; bad input.
#include "factors/dd_atmosphere_terms.h"

#include "factors/dd_carrier_factor.h"
#include "factors/dd_pseudorange_factor.h"
#include "jacobian_check.h"
#include "slipguard/core/error.h"
#include "synthetic_geometry.h"

#include <gtest/gtest.h>

#include <memory>

namespace slipguard::factors {
namespace {

using test::Blocks;

constexpr double kLambdaL1 = constants::kSpeedOfLight / constants::kFreqL1;
constexpr double kFreqL2 = 1227.60e6;

struct Pair {
  DdSatellites sats;
  double baseTerm = 0.0;
  double geometry = 0.0;  // DD range at the rover truth minus baseTerm
};

Pair makePair() {
  const Eigen::Vector3d rover = test::roverPosition(), base = test::basePosition();
  Pair p;
  p.sats.sat = test::satelliteAt(rover, 310.0, 28.0);
  p.sats.ref = test::satelliteAt(rover, 95.0, 66.0);
  Eigen::Vector3d d;
  const double at = [&](const Eigen::Vector3d& x) {
    return sagnacRange(p.sats.sat, x.data(), d) - sagnacRange(p.sats.ref, x.data(), d);
  }(base);
  p.baseTerm = at;
  p.geometry = [&](const Eigen::Vector3d& x) { return sagnacRange(p.sats.sat, x.data(), d) - sagnacRange(p.sats.ref, x.data(), d); }(rover) -
               p.baseTerm;
  return p;
}

TEST(DdAtmosphereTerms, ResidualMovesByCoefficientOverSigma) {
  const Pair pr = makePair();
  const double sigma = 0.003, nSat = 12.0, nRef = -7.0;
  const double observed = pr.geometry + kLambdaL1 * (nSat - nRef);
  const Eigen::Vector3d p = test::roverPosition();
  const double cSat = ionosphereCoefficient(constants::kFreqL1, true), cRef = -ionosphereCoefficient(constants::kFreqL1, true);
  const double cWet = 1.7;
  DdAtmosphereTerms cost(DoubleDifferencedCarrierFactor::Create(pr.sats, observed, pr.baseTerm, kLambdaL1, sigma),
                         {cSat, cRef, cWet}, sigma);
  auto at = [&](double iSat, double iRef, double wet) {
    return test::evaluateResiduals(cost, {{p.x(), p.y(), p.z()}, {nSat}, {nRef}, {iSat}, {iRef}, {wet}})[0];
  };
  EXPECT_NEAR(at(0, 0, 0), 0.0, 1e-5);
  // 1 cm more ionosphere on the satellite advances its carrier by 1 cm: -3.333 sigmas.
  EXPECT_NEAR(at(0.01, 0, 0), -0.01 / sigma, 1e-5);
  EXPECT_NEAR(at(0, 0.01, 0), 0.01 / sigma, 1e-5);
  EXPECT_NEAR(at(0.01, 0.01, 0), 0.0, 1e-5);  // a common ionosphere cancels in the DD
  EXPECT_NEAR(at(0, 0, 0.01), cWet * 0.01 / sigma, 1e-5);
  // Code: the opposite sign; on L2 the delay is (f1/f2)^2 = 1.6469 times that of L1.
  EXPECT_NEAR(ionosphereCoefficient(constants::kFreqL1, false), 1.0, 1e-15);
  EXPECT_NEAR(ionosphereCoefficient(kFreqL2, false), 1.646944, 1e-6);
  EXPECT_NEAR(ionosphereCoefficient(kFreqL2, true), -1.646944, 1e-6);
  DdAtmosphereTerms code(DoubleDifferencedPseudorangeFactor::Create(pr.sats, pr.geometry, pr.baseTerm, 0.3),
                         {ionosphereCoefficient(kFreqL2, false), -ionosphereCoefficient(kFreqL2, false)}, 0.3);
  EXPECT_NEAR(test::evaluateResiduals(code, {{p.x(), p.y(), p.z()}, {0.1}, {0.0}})[0], 0.1 * 1.646944 / 0.3, 1e-6);
}

TEST(DdAtmosphereTerms, JacobiansMatchNumericDifferences) {
  const Pair pr = makePair();
  const double sigma = 0.004;
  DdAtmosphereTerms cost(DoubleDifferencedCarrierFactor::Create(pr.sats, pr.geometry + 0.02, pr.baseTerm, kLambdaL1, sigma),
                         {ionosphereCoefficient(kFreqL2, true), -ionosphereCoefficient(kFreqL2, true), 2.3}, sigma);
  const Eigen::Vector3d p = test::roverPosition() + Eigen::Vector3d(3.0, -2.0, 5.0);
  const Blocks blocks{{p.x(), p.y(), p.z()}, {1234.3}, {-87.6}, {0.12}, {-0.05}, {0.03}};
  EXPECT_TRUE(test::jacobiansMatchNumeric(cost, blocks));
  EXPECT_EQ(cost.parameter_block_sizes(), (std::vector<int32_t>{3, 1, 1, 1, 1, 1}));
}

TEST(DdAtmosphereTerms, RejectsBadInput) {
  const Pair pr = makePair();
  auto inner = [&] { return DoubleDifferencedPseudorangeFactor::Create(pr.sats, pr.geometry, pr.baseTerm, 0.3); };
  EXPECT_THROW(DdAtmosphereTerms(nullptr, {1.0}, 0.3), Error);
  EXPECT_THROW(DdAtmosphereTerms(inner(), {1.0}, 0.0), Error);
  EXPECT_THROW(DdAtmosphereTerms(inner(), {std::nan("")}, 0.3), Error);
  EXPECT_NO_THROW(DdAtmosphereTerms(inner(), {1.0}, 0.3));
}

}  // namespace
}  // namespace slipguard::factors
