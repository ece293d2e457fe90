// AttitudeRandomWalkFactor: zero for the same attitude (and for q_j = -q_i), a known rotation
// about one body axis of state i over sqrt(Q dt), Jacobians of both blocks against numeric
// differences, bad input.
#include "factors/attitude_random_walk_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/error.h"
#include "slipguard/core/rotations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace slipguard::factors {
namespace {

std::vector<double> block(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

TEST(AttitudeRandomWalkFactor, ResidualIsTheRotationBetweenOverItsSigma) {
  const double dt = 4.0, density = 0.01;  // sigma 0.2 rad over the 4 s
  std::unique_ptr<ceres::CostFunction> cost(AttitudeRandomWalkFactor::Create(dt, density));
  const Eigen::Quaterniond qi = quaternionExp(Eigen::Vector3d(0.3, -0.8, 1.9));
  for (double r : test::evaluateResiduals(*cost, {block(qi), block(qi)})) EXPECT_NEAR(r, 0.0, 1e-12);
  const Eigen::Quaterniond flipped(-qi.w(), -qi.x(), -qi.y(), -qi.z());
  for (double r : test::evaluateResiduals(*cost, {block(qi), block(flipped)})) EXPECT_NEAR(r, 0.0, 1e-12);
  // A turn of 0.1 rad about body z of state i: residual (0, 0, 0.1 / 0.2).
  const auto r = test::evaluateResiduals(*cost, {block(qi), block(qi * quaternionExp(Eigen::Vector3d(0.0, 0.0, 0.1)))});
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  EXPECT_NEAR(r[2], 0.5, 1e-9);
  EXPECT_NEAR(AttitudeRandomWalkFactor(dt, density).weight(), 1.0 / std::sqrt(density * dt), 1e-15);
}

TEST(AttitudeRandomWalkFactor, JacobiansMatchNumericDifferences) {
  std::unique_ptr<ceres::CostFunction> cost(AttitudeRandomWalkFactor::Create(2.5, 0.09));
  const Eigen::Quaterniond qi = quaternionExp(Eigen::Vector3d(-1.1, 0.4, 2.2));
  const Eigen::Quaterniond qj = qi * quaternionExp(Eigen::Vector3d(0.2, -0.3, 0.6));
  EXPECT_TRUE(test::jacobiansMatchNumeric(*cost, {block(qi), block(qj)}));
}

TEST(AttitudeRandomWalkFactor, RefusesBadInput) {
  EXPECT_THROW(AttitudeRandomWalkFactor(0.0, 0.1), Error);
  EXPECT_THROW(AttitudeRandomWalkFactor(1.0, -0.1), Error);
  EXPECT_THROW(AttitudeRandomWalkFactor(std::nan(""), 0.1), Error);
}

}  // namespace
}  // namespace slipguard::factors
