// DoubleDifferencedDopplerFactor: zero residual at the true position and velocity, offset /
// sigma, the velocity sensitivity along a line of sight, Jacobians of both blocks against
// numeric differences, bad input.
#include "factors/dd_doppler_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/error.h"
#include "synthetic_geometry.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace slipguard::factors {
namespace {

using test::Blocks;

// The model written out independently of the factor.
double rangeRate(const Eigen::Vector3d& s, const Eigen::Vector3d& sv, const Eigen::Vector3d& p,
                 const Eigen::Vector3d& v) {
  const double omegaOverC = constants::kEarthRotationRate / constants::kSpeedOfLight;
  const Eigen::Vector3d e = (s - p).normalized();
  return e.dot(sv - v) + omegaOverC * (sv.x() * p.y() + s.x() * v.y() - sv.y() * p.x() - s.y() * v.x());
}

const Eigen::Vector3d kRoverVelocity(8.5, -3.0, 1.2);  // m/s, ECEF

struct Case {
  DdSatellites sats;
  double baseTerm = 0.0, observed = 0.0;
};

Case makeCase(double az, double el, double refAz, double refEl) {
  const Eigen::Vector3d rover = test::roverPosition(), base = test::basePosition();
  Case c;
  c.sats.sat = test::satelliteAt(rover, az, el);
  c.sats.ref = test::satelliteAt(rover, refAz, refEl);
  c.sats.satVelocity = test::satelliteVelocity(c.sats.sat);
  c.sats.refVelocity = test::satelliteVelocity(c.sats.ref);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  c.baseTerm = rangeRate(c.sats.sat, c.sats.satVelocity, base, zero) - rangeRate(c.sats.ref, c.sats.refVelocity, base, zero);
  c.observed = rangeRate(c.sats.sat, c.sats.satVelocity, rover, kRoverVelocity) -
               rangeRate(c.sats.ref, c.sats.refVelocity, rover, kRoverVelocity) - c.baseTerm;
  return c;
}

Blocks blocksAt(const Eigen::Vector3d& p, const Eigen::Vector3d& v) { return {{p.x(), p.y(), p.z()}, {v.x(), v.y(), v.z()}}; }

TEST(DoubleDifferencedDopplerFactor, ResidualValues) {
  const Case c = makeCase(130.0, 40.0, 250.0, 75.0);
  const double sigma = 0.05;
  const Eigen::Vector3d p = test::roverPosition();
  std::unique_ptr<ceres::CostFunction> cost(DoubleDifferencedDopplerFactor::Create(c.sats, c.observed, c.baseTerm, sigma));
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, kRoverVelocity))[0], 0.0, 1e-9);
  // Not a trivial zero: the satellites' motion makes the base's DD range rate hundreds of m/s,
  // the rover's motion leaves a few m/s after the base is subtracted.
  EXPECT_GT(std::abs(c.baseTerm), 100.0);
  EXPECT_GT(std::abs(c.observed), 1.0);

  std::unique_ptr<ceres::CostFunction> offset(
      DoubleDifferencedDopplerFactor::Create(c.sats, c.observed + 0.02, c.baseTerm, sigma));
  EXPECT_NEAR(test::evaluateResiduals(*offset, blocksAt(p, kRoverVelocity))[0], -0.4, 1e-9);

  // 1 m/s more towards the non-reference satellite: its range rate drops by 1 m/s, the
  // reference's by the cosine between the lines of sight; the Sagnac rate adds
  // (omega/c) ((s - r)_x e_y - (s - r)_y e_x), a few 1e-6 m/s.
  const Eigen::Vector3d e = (c.sats.sat - p).normalized(), eRef = (c.sats.ref - p).normalized();
  const Eigen::Vector3d sr = c.sats.sat - c.sats.ref;
  const double sagnac = constants::kEarthRotationRate / constants::kSpeedOfLight * (sr.x() * e.y() - sr.y() * e.x());
  EXPECT_NEAR(test::evaluateResiduals(*cost, blocksAt(p, kRoverVelocity + e))[0],
              (-1.0 + e.dot(eRef) + sagnac) / sigma, 1e-9);
}

TEST(DoubleDifferencedDopplerFactor, JacobiansMatchNumericDifferences) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> offset(-100.0, 100.0), speed(-30.0, 30.0), angle(0.0, 360.0),
      elevation(10.0, 85.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Case c = makeCase(angle(rng), elevation(rng), angle(rng), elevation(rng));
    std::unique_ptr<ceres::CostFunction> cost(DoubleDifferencedDopplerFactor::Create(c.sats, c.observed, c.baseTerm, 0.05));
    const Eigen::Vector3d p = test::roverPosition() + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    const Eigen::Vector3d v(speed(rng), speed(rng), speed(rng));
    EXPECT_TRUE(test::jacobiansMatchNumeric(*cost, blocksAt(p, v))) << "trial " << trial;
    // The analytic cost function against automatic differentiation of the template.
    const ceres::AutoDiffCostFunction<DoubleDifferencedDopplerFactor, 1, 3, 3> reference(
        new DoubleDifferencedDopplerFactor(c.sats, c.observed, c.baseTerm, 0.05));
    EXPECT_TRUE(test::sameResidualsAndJacobians(*cost, reference, blocksAt(p, v), 1e-9)) << "trial " << trial;
  }
}

TEST(DoubleDifferencedDopplerFactor, RejectsBadInput) {
  const Case c = makeCase(130.0, 40.0, 250.0, 75.0);
  EXPECT_THROW(DoubleDifferencedDopplerFactor(c.sats, c.observed, c.baseTerm, 0.0), Error);
  EXPECT_THROW(DoubleDifferencedDopplerFactor(c.sats, std::nan(""), c.baseTerm, 0.05), Error);
  EXPECT_THROW(DoubleDifferencedDopplerFactor(c.sats, c.observed, INFINITY, 0.05), Error);
  DdSatellites badVelocity = c.sats;
  badVelocity.refVelocity.y() = std::nan("");
  EXPECT_THROW(DoubleDifferencedDopplerFactor(badVelocity, c.observed, c.baseTerm, 0.05), Error);
  EXPECT_NO_THROW(DoubleDifferencedDopplerFactor(c.sats, c.observed, c.baseTerm, 0.05));
}

}  // namespace
}  // namespace slipguard::factors
