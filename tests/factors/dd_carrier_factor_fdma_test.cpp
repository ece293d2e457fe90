// DoubleDifferencedCarrierFactor with GLONASS FDMA wavelengths (one per satellite): zero residual
// at the truth, lambda_i / sigma per cycle of N_sat and -lambda_r / sigma per cycle of N_ref, the
// unobservable direction is the common shift in metres (N + c / lambda), not in cycles; the
// Jacobians of all blocks against numeric differences and automatic differentiation, alone and
// through the lever-arm adapter; the one-wavelength constructor is the equal-wavelength case.
#include "factors/antenna_lever_arm.h"
#include "factors/dd_carrier_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/error.h"
#include "slipguard/core/rotations.h"
#include "synthetic_geometry.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace slipguard::factors {
namespace {

using test::Blocks;

double lambdaG1(int k) { return constants::kSpeedOfLight / (1602.0e6 + 0.5625e6 * k); }

double range(const Eigen::Vector3d& sat, const Eigen::Vector3d& p) {
  const double omegaOverC = constants::kEarthRotationRate / constants::kSpeedOfLight;
  return (sat - p).norm() + omegaOverC * (sat.x() * p.y() - sat.y() * p.x());
}

struct Case {
  DdSatellites sats;
  double lambdaSat = 0, lambdaRef = 0;
  double baseTerm = 0.0, observed = 0.0;
  double nSat = 0.0, nRef = 0.0;
};

Case makeCase(double az, double el, double refAz, double refEl, int kSat, int kRef, double nSat, double nRef) {
  const Eigen::Vector3d rover = test::roverPosition(), base = test::basePosition();
  Case c;
  c.sats.sat = test::satelliteAt(rover, az, el);
  c.sats.ref = test::satelliteAt(rover, refAz, refEl);
  c.lambdaSat = lambdaG1(kSat);
  c.lambdaRef = lambdaG1(kRef);
  c.nSat = nSat;
  c.nRef = nRef;
  c.baseTerm = (range(c.sats.sat, base) - range(c.sats.ref, base)) - 0.012;
  c.observed = (range(c.sats.sat, rover) - range(c.sats.ref, rover)) - c.baseTerm + c.lambdaSat * nSat - c.lambdaRef * nRef;
  return c;
}

Blocks blocksAt(const Eigen::Vector3d& p, double nSat, double nRef) { return {{p.x(), p.y(), p.z()}, {nSat}, {nRef}}; }

std::unique_ptr<ceres::CostFunction> costOf(const Case& c, double sigma, double observedOffset = 0.0) {
  return std::unique_ptr<ceres::CostFunction>(DoubleDifferencedCarrierFactor::Create(
      c.sats, c.observed + observedOffset, c.baseTerm, c.lambdaSat, c.lambdaRef, sigma));
}

TEST(DoubleDifferencedCarrierFactorFdma, ResidualValuesAndTheMetreNullSpace) {
  const Case c = makeCase(310.0, 28.0, 95.0, 66.0, -7, 6, 1234567.0, -2345678.0);
  const double sigma = 0.004;
  const Eigen::Vector3d p = test::roverPosition();
  const auto cost = costOf(c, sigma);
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, c.nSat, c.nRef))[0], 0.0, 1e-5);
  EXPECT_NEAR(test::evaluateResiduals(*costOf(c, sigma, -0.01), blocksAt(p, c.nSat, c.nRef))[0], 2.5, 1e-5);
  // A cycle of each satellite weighs its own wavelength.
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, c.nSat + 1.0, c.nRef))[0], c.lambdaSat / sigma, 1e-5);
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, c.nSat, c.nRef + 1.0))[0], -c.lambdaRef / sigma, 1e-5);
  // A common shift of k cycles is seen: (lambda_i - lambda_r) k = -87 um per cycle for k -7 vs 6.
  const double k = 100.0;
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, c.nSat + k, c.nRef + k))[0],
              (c.lambdaSat - c.lambdaRef) * k / sigma, 1e-5);
  EXPECT_GT(std::abs((c.lambdaSat - c.lambdaRef) * k / sigma), 2.0);
  // The common shift in metres (N + d / lambda) is not: that is the SD parameterisation's null space.
  const double d = 3.7;  // m
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, c.nSat + d / c.lambdaSat, c.nRef + d / c.lambdaRef))[0], 0.0,
              1e-5);
}

TEST(DoubleDifferencedCarrierFactorFdma, JacobiansMatchNumericAndAutomaticDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> offset(-50.0, 50.0), angle(0.0, 360.0), elevation(10.0, 85.0),
      cycles(-1e6, 1e6);
  std::uniform_int_distribution<int> channel(-7, 6);
  for (int trial = 0; trial < 5; ++trial) {
    const Case c = makeCase(angle(rng), elevation(rng), angle(rng), elevation(rng), channel(rng), channel(rng),
                            std::round(cycles(rng)), std::round(cycles(rng)));
    const auto cost = costOf(c, 0.003);
    const Eigen::Vector3d p = test::roverPosition() + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    const Blocks at = blocksAt(p, c.nSat + 0.3, c.nRef - 2.7);
    EXPECT_TRUE(test::jacobiansMatchNumeric(*cost, at)) << "trial " << trial;
    const ceres::AutoDiffCostFunction<DoubleDifferencedCarrierFactor, 1, 3, 1, 1> reference(
        new DoubleDifferencedCarrierFactor(c.sats, c.observed, c.baseTerm, c.lambdaSat, c.lambdaRef, 0.003));
    EXPECT_TRUE(test::sameResidualsAndJacobians(*cost, reference, at, 3e-6)) << "trial " << trial;
  }
}

TEST(DoubleDifferencedCarrierFactorFdma, LeverArmAdapterCarriesBothWavelengths) {
  const Case c = makeCase(200.0, 40.0, 20.0, 75.0, -3, 4, 5000.0, -7000.0);
  const Eigen::Vector3d lever(0.1, -0.2, 0.3);
  const Eigen::Quaterniond q = quaternionExp(Eigen::Vector3d(0.3, -0.2, 1.1));
  const Eigen::Vector3d imu = test::roverPosition() - q * lever + Eigen::Vector3d(0.4, -0.3, 0.2);
  const DoubleDifferencedCarrierFactor inner(c.sats, c.observed, c.baseTerm, c.lambdaSat, c.lambdaRef, 0.004);
  std::unique_ptr<ceres::CostFunction> analytic(LeverArmCarrierFactor::Create(inner, lever));
  const ceres::AutoDiffCostFunction<LeverArmCarrierFactor, 1, 3, 4, 1, 1> reference(new LeverArmCarrierFactor(inner, lever));
  const Blocks at{{imu.x(), imu.y(), imu.z()}, {q.x(), q.y(), q.z(), q.w()}, {c.nSat + 0.4}, {c.nRef - 1.2}};
  EXPECT_TRUE(test::sameResidualsAndJacobians(*analytic, reference, at, 3e-6));
  const LeverArmCarrierFactor adapter(inner, lever);
  EXPECT_DOUBLE_EQ(adapter.satAmbiguityGradient(), c.lambdaSat / 0.004);
  EXPECT_DOUBLE_EQ(adapter.refAmbiguityGradient(), -c.lambdaRef / 0.004);
}

TEST(DoubleDifferencedCarrierFactorFdma, OneWavelengthIsTheEqualCaseAndBadWavelengthsThrow) {
  const Case c = makeCase(310.0, 28.0, 95.0, 66.0, 0, 0, 10.0, 20.0);
  const Eigen::Vector3d p = test::roverPosition() + Eigen::Vector3d(1.0, -2.0, 0.5);
  std::unique_ptr<ceres::CostFunction> one(
      DoubleDifferencedCarrierFactor::Create(c.sats, c.observed, c.baseTerm, c.lambdaSat, 0.004));
  const auto two = costOf(c, 0.004);
  EXPECT_EQ(test::evaluateResiduals(*one, blocksAt(p, 10.3, 19.1))[0], test::evaluateResiduals(*two, blocksAt(p, 10.3, 19.1))[0]);
  EXPECT_THROW(DoubleDifferencedCarrierFactor(c.sats, c.observed, c.baseTerm, lambdaG1(1), 0.0, 0.003), Error);
  EXPECT_THROW(DoubleDifferencedCarrierFactor(c.sats, c.observed, c.baseTerm, -lambdaG1(1), lambdaG1(2), 0.003), Error);
  EXPECT_NO_THROW(DoubleDifferencedCarrierFactor(c.sats, c.observed, c.baseTerm, lambdaG1(1), lambdaG1(2), 0.003));
}

}  // namespace
}  // namespace slipguard::factors
