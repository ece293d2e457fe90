// DoubleDifferencedCarrierFactor: zero residual at the truth (position and SD ambiguities),
// offset / sigma, lambda / sigma per cycle of N_sat and -lambda / sigma per cycle of N_ref, the
// common shift of both SD ambiguities (the null space) leaves it unchanged, Jacobians of all
// three blocks against numeric differences, bad input.
#include "factors/dd_carrier_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/error.h"
#include "synthetic_geometry.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace slipguard::factors {
namespace {

using test::Blocks;

constexpr double kLambdaL1 = constants::kSpeedOfLight / constants::kFreqL1;  // 0.1903 m

double range(const Eigen::Vector3d& sat, const Eigen::Vector3d& p) {
  const double omegaOverC = constants::kEarthRotationRate / constants::kSpeedOfLight;
  return (sat - p).norm() + omegaOverC * (sat.x() * p.y() - sat.y() * p.x());
}

struct Case {
  DdSatellites sats;
  double baseTerm = 0.0, observed = 0.0;
  double nSat = 0.0, nRef = 0.0;  // true SD ambiguities, cycles
};

Case makeCase(double az, double el, double refAz, double refEl, double nSat, double nRef) {
  const Eigen::Vector3d rover = test::roverPosition(), base = test::basePosition();
  Case c;
  c.sats.sat = test::satelliteAt(rover, az, el);
  c.sats.ref = test::satelliteAt(rover, refAz, refEl);
  c.nSat = nSat;
  c.nRef = nRef;
  c.baseTerm = (range(c.sats.sat, base) - range(c.sats.ref, base)) - 0.012;
  c.observed = (range(c.sats.sat, rover) - range(c.sats.ref, rover)) - c.baseTerm + kLambdaL1 * (nSat - nRef);
  return c;
}

Blocks blocksAt(const Eigen::Vector3d& p, double nSat, double nRef) { return {{p.x(), p.y(), p.z()}, {nSat}, {nRef}}; }

TEST(DoubleDifferencedCarrierFactor, ResidualValues) {
  const Case c = makeCase(310.0, 28.0, 95.0, 66.0, 1234567.0, -2345678.0);
  const double sigma = 0.004;
  const Eigen::Vector3d p = test::roverPosition();
  std::unique_ptr<ceres::CostFunction> cost(
      DoubleDifferencedCarrierFactor::Create(c.sats, c.observed, c.baseTerm, kLambdaL1, sigma));
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, c.nSat, c.nRef))[0], 0.0, 1e-5);  // 4e-8 m

  std::unique_ptr<ceres::CostFunction> offset(
      DoubleDifferencedCarrierFactor::Create(c.sats, c.observed - 0.01, c.baseTerm, kLambdaL1, sigma));
  EXPECT_NEAR(test::evaluateResiduals(*offset, blocksAt(p, c.nSat, c.nRef))[0], 2.5, 1e-5);

  // One cycle on N_sat: +lambda / sigma; one on N_ref: -lambda / sigma (47.5734 each).
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, c.nSat + 1.0, c.nRef))[0], kLambdaL1 / sigma, 1e-5);
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, c.nSat, c.nRef + 1.0))[0], -kLambdaL1 / sigma, 1e-5);
  EXPECT_NEAR(kLambdaL1 / sigma, 47.57342, 1e-5);  // lambda = c / 1575.42 MHz = 0.19029367 m

  // The common shift of all SD ambiguities is unobservable: the residual does not change.
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, c.nSat + 17.0, c.nRef + 17.0))[0], 0.0, 1e-5);
}

TEST(DoubleDifferencedCarrierFactor, JacobiansMatchNumericDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-50.0, 50.0), angle(0.0, 360.0), elevation(10.0, 85.0),
      cycles(-1e6, 1e6);
  for (int trial = 0; trial < 5; ++trial) {
    const Case c = makeCase(angle(rng), elevation(rng), angle(rng), elevation(rng), std::round(cycles(rng)),
                            std::round(cycles(rng)));
    std::unique_ptr<ceres::CostFunction> cost(
        DoubleDifferencedCarrierFactor::Create(c.sats, c.observed, c.baseTerm, kLambdaL1, 0.003));
    const Eigen::Vector3d p = test::roverPosition() + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    EXPECT_TRUE(test::jacobiansMatchNumeric(*cost, blocksAt(p, c.nSat + 0.3, c.nRef - 2.7))) << "trial " << trial;
    // The analytic cost function against automatic differentiation of the template: residuals
    // to the ranges' rounding (4e-9 m / sigma), Jacobians to 1e-10.
    const ceres::AutoDiffCostFunction<DoubleDifferencedCarrierFactor, 1, 3, 1, 1> reference(
        new DoubleDifferencedCarrierFactor(c.sats, c.observed, c.baseTerm, kLambdaL1, 0.003));
    EXPECT_TRUE(test::sameResidualsAndJacobians(*cost, reference, blocksAt(p, c.nSat + 0.3, c.nRef - 2.7), 3e-6))
        << "trial " << trial;
  }
}

TEST(DoubleDifferencedCarrierFactor, RejectsBadInput) {
  const Case c = makeCase(310.0, 28.0, 95.0, 66.0, 10.0, 20.0);
  EXPECT_THROW(DoubleDifferencedCarrierFactor(c.sats, c.observed, c.baseTerm, 0.0, 0.003), Error);
  EXPECT_THROW(DoubleDifferencedCarrierFactor(c.sats, c.observed, c.baseTerm, -kLambdaL1, 0.003), Error);
  EXPECT_THROW(DoubleDifferencedCarrierFactor(c.sats, c.observed, c.baseTerm, kLambdaL1, 0.0), Error);
  EXPECT_THROW(DoubleDifferencedCarrierFactor(c.sats, std::nan(""), c.baseTerm, kLambdaL1, 0.003), Error);
  EXPECT_THROW(DoubleDifferencedCarrierFactor(c.sats, c.observed, std::nan(""), kLambdaL1, 0.003), Error);
  DdSatellites same = c.sats;
  same.sat = same.ref;
  EXPECT_THROW(DoubleDifferencedCarrierFactor(same, c.observed, c.baseTerm, kLambdaL1, 0.003), Error);
  EXPECT_NO_THROW(DoubleDifferencedCarrierFactor(c.sats, c.observed, c.baseTerm, kLambdaL1, 0.003));
}

}  // namespace
}  // namespace slipguard::factors
