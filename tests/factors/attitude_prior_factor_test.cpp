// AttitudePriorFactor: zero at the mean, a known rotation about one body axis over its sigma,
// Jacobian against numeric differences, bad input.
#include "factors/attitude_prior_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/error.h"
#include "slipguard/core/rotations.h"

#include <gtest/gtest.h>

#include <memory>

namespace slipguard::factors {
namespace {

std::vector<double> block(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

TEST(AttitudePriorFactor, ResidualIsTheBodyRotationFromTheMeanOverSigma) {
  const Eigen::Quaterniond mean = quaternionExp(Eigen::Vector3d(0.3, -0.8, 1.9));
  const Eigen::Vector3d sigma(0.01, 0.02, 0.5);
  std::unique_ptr<ceres::CostFunction> cost(AttitudePriorFactor::Create(mean, sigma));
  for (double r : test::evaluateResiduals(*cost, {block(mean)})) EXPECT_NEAR(r, 0.0, 1e-12);
  const auto r = test::evaluateResiduals(*cost, {block(mean * quaternionExp(Eigen::Vector3d(0.0, 0.01, 0.0)))});
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.5, 1e-9);
  EXPECT_NEAR(r[2], 0.0, 1e-12);
  // -q is the same attitude.
  const Eigen::Quaterniond flipped(-mean.w(), -mean.x(), -mean.y(), -mean.z());
  for (double x : test::evaluateResiduals(*cost, {block(flipped)})) EXPECT_NEAR(x, 0.0, 1e-12);
  EXPECT_TRUE(test::jacobiansMatchNumeric(*cost, {block(mean * quaternionExp(Eigen::Vector3d(0.1, -0.2, 0.3)))}));
}

TEST(AttitudePriorFactor, RefusesBadSigmasAndNonUnitMeans) {
  EXPECT_THROW(AttitudePriorFactor(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1, 0.0, 0.1)), Error);
  EXPECT_THROW(AttitudePriorFactor(Eigen::Quaterniond(2.0, 0, 0, 0), Eigen::Vector3d::Constant(0.1)), Error);
}

}  // namespace
}  // namespace slipguard::factors
