// DoubleDifferencedPseudorangeFactor: zero residual when the observation is generated from the
// same model at the true position, offset / sigma when it is offset, Jacobian against numeric
// differences at random positions, bad input.
#include "factors/dd_pseudorange_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/error.h"
#include "synthetic_geometry.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace slipguard::factors {
namespace {

using test::Blocks;

// The model written out independently of the factor: Eigen norms and the Sagnac term.
double range(const Eigen::Vector3d& sat, const Eigen::Vector3d& p) {
  const double omegaOverC = constants::kEarthRotationRate / constants::kSpeedOfLight;
  return (sat - p).norm() + omegaOverC * (sat.x() * p.y() - sat.y() * p.x());
}

struct Case {
  DdSatellites sats;
  double baseTerm = 0.0;
  double observed = 0.0;  // generated at the true rover position
};

Case makeCase(double az, double el, double refAz, double refEl) {
  const Eigen::Vector3d rover = test::roverPosition(), base = test::basePosition();
  Case c;
  c.sats.sat = test::satelliteAt(rover, az, el);
  c.sats.ref = test::satelliteAt(rover, refAz, refEl);
  const double modelDifference = 0.37;  // e.g. a troposphere difference, m
  c.baseTerm = (range(c.sats.sat, base) - range(c.sats.ref, base)) - modelDifference;
  c.observed = (range(c.sats.sat, rover) - range(c.sats.ref, rover)) - c.baseTerm;
  return c;
}

TEST(DoubleDifferencedPseudorangeFactor, ResidualZeroAtTruthAndOffsetOverSigma) {
  const Case c = makeCase(75.0, 22.0, 200.0, 71.0);
  const double sigma = 0.4;
  const Blocks truth = {{test::roverPosition().x(), test::roverPosition().y(), test::roverPosition().z()}};
  std::unique_ptr<ceres::CostFunction> exact(
      DoubleDifferencedPseudorangeFactor::Create(c.sats, c.observed, c.baseTerm, sigma));
  EXPECT_NEAR(test::evaluateResiduals(*exact, truth)[0], 0.0, 1e-7);

  std::unique_ptr<ceres::CostFunction> offset(
      DoubleDifferencedPseudorangeFactor::Create(c.sats, c.observed + 1.5, c.baseTerm, sigma));
  EXPECT_NEAR(test::evaluateResiduals(*offset, truth)[0], -1.5 / sigma, 1e-7);

  // Moving the rover 2 m along the non-reference line of sight shortens its range by 2 m and
  // the reference range by 2 m times the cosine between the lines of sight; the Sagnac term
  // changes by (omega/c) 2 ((s - r)_x e_y - (s - r)_y e_x), ~1e-5 m (curvature: 1e-7 m).
  const Eigen::Vector3d rover = test::roverPosition();
  const Eigen::Vector3d e = (c.sats.sat - rover).normalized(), eRef = (c.sats.ref - rover).normalized();
  const Eigen::Vector3d sr = c.sats.sat - c.sats.ref;
  const double sagnac = constants::kEarthRotationRate / constants::kSpeedOfLight * 2.0 * (sr.x() * e.y() - sr.y() * e.x());
  const Eigen::Vector3d moved = rover + 2.0 * e;
  const double expected = (-2.0 + 2.0 * e.dot(eRef) + sagnac) / sigma;
  EXPECT_NEAR(test::evaluateResiduals(*exact, {{moved.x(), moved.y(), moved.z()}})[0], expected, 1e-6);
}

TEST(DoubleDifferencedPseudorangeFactor, JacobianMatchesNumericDifferences) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> offset(-200.0, 200.0), angle(0.0, 360.0), elevation(10.0, 85.0);
  for (int trial = 0; trial < 5; ++trial) {
    const Case c = makeCase(angle(rng), elevation(rng), angle(rng), elevation(rng));
    std::unique_ptr<ceres::CostFunction> cost(
        DoubleDifferencedPseudorangeFactor::Create(c.sats, c.observed, c.baseTerm, 0.3));
    const Eigen::Vector3d p = test::roverPosition() + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    EXPECT_TRUE(test::jacobiansMatchNumeric(*cost, {{p.x(), p.y(), p.z()}})) << "trial " << trial;
    // The analytic cost function against automatic differentiation of the template.
    const ceres::AutoDiffCostFunction<DoubleDifferencedPseudorangeFactor, 1, 3> reference(
        new DoubleDifferencedPseudorangeFactor(c.sats, c.observed, c.baseTerm, 0.3));
    EXPECT_TRUE(test::sameResidualsAndJacobians(*cost, reference, {{p.x(), p.y(), p.z()}}, 3e-8)) << "trial " << trial;
  }
}

TEST(DoubleDifferencedPseudorangeFactor, RejectsBadInput) {
  const Case c = makeCase(75.0, 22.0, 200.0, 71.0);
  EXPECT_THROW(DoubleDifferencedPseudorangeFactor(c.sats, c.observed, c.baseTerm, 0.0), Error);
  EXPECT_THROW(DoubleDifferencedPseudorangeFactor(c.sats, c.observed, c.baseTerm, -0.3), Error);
  EXPECT_THROW(DoubleDifferencedPseudorangeFactor(c.sats, std::nan(""), c.baseTerm, 0.3), Error);
  EXPECT_THROW(DoubleDifferencedPseudorangeFactor(c.sats, c.observed, INFINITY, 0.3), Error);
  DdSatellites same = c.sats;
  same.ref = same.sat;
  EXPECT_THROW(DoubleDifferencedPseudorangeFactor(same, c.observed, c.baseTerm, 0.3), Error);
  DdSatellites nan = c.sats;
  nan.sat.x() = std::nan("");
  EXPECT_THROW(DoubleDifferencedPseudorangeFactor(nan, c.observed, c.baseTerm, 0.3), Error);
  EXPECT_NO_THROW(DoubleDifferencedPseudorangeFactor(c.sats, c.observed, c.baseTerm, 0.3));
}

}  // namespace
}  // namespace slipguard::factors
