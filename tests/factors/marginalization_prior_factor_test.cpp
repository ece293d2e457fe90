// MarginalizationPriorFactor: the residual J0 (x ⊟ x0) + r0 by hand, the quaternion difference is
// exactly ceres::EigenQuaternionManifold::Minus (and inverts its Plus), analytic Jacobians against
// numeric differences for Euclidean, quaternion and mixed blocks (at x0 itself, where the log map
// takes its series, and across the q / -q sign), a solve lands on x0 ⊞ (-J0^-1 r0), and bad input
// is refused.
#include "factors/marginalization_prior_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/error.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

namespace slipguard::factors {
namespace {

using Kind = MarginalizationPriorFactor::Kind;

Eigen::Quaterniond rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

std::vector<double> coeffs(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }

MarginalizationPriorFactor::Block block(Kind kind, const Eigen::VectorXd& x0) { return {kind, x0}; }

TEST(MarginalizationPriorFactor, EuclideanResidualByHand) {
  Eigen::MatrixXd J0(2, 3);
  J0 << 1.0, 2.0, 0.0, 0.0, -1.0, 3.0;
  const MarginalizationPriorFactor prior({block(Kind::kEuclidean, Eigen::Vector3d(1.0, 2.0, 3.0))}, J0,
                                         Eigen::Vector2d(0.5, -0.5));
  EXPECT_EQ(prior.num_residuals(), 2);
  // dx = (1, -1, 2): r = (1 - 2 + 0.5, 1 + 6 - 0.5) = (-0.5, 6.5).
  const std::vector<double> r = test::evaluateResiduals(prior, {{2.0, 1.0, 5.0}});
  EXPECT_DOUBLE_EQ(r[0], -0.5);
  EXPECT_DOUBLE_EQ(r[1], 6.5);
  EXPECT_TRUE(test::jacobiansMatchNumeric(prior, {{2.0, 1.0, 5.0}}));
}

TEST(MarginalizationPriorFactor, QuaternionDifferenceIsCeresMinus) {
  const Eigen::Quaterniond q0 = rotation(0.7, {1.0, -2.0, 0.5});
  const MarginalizationPriorFactor prior({block(Kind::kEigenQuaternion, q0.coeffs())}, Eigen::Matrix3d::Identity(),
                                         Eigen::Vector3d::Zero());
  const ceres::EigenQuaternionManifold manifold;
  for (const Eigen::Quaterniond& q : {rotation(0.2, {0.0, 0.0, 1.0}) * q0, rotation(2.5, {1.0, 1.0, 0.0}) * q0,
                                      rotation(-1e-9, {0.3, 1.0, 0.0}) * q0, q0}) {
    const std::vector<double> x = coeffs(q);
    const double* p[] = {x.data()};
    double expected[3];
    ASSERT_TRUE(manifold.Minus(x.data(), q0.coeffs().data(), expected));
    const Eigen::Vector3d d = prior.tangentDifference(p);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(d[k], expected[k], 1e-15) << k;
    // The same rotation stored as -q gives the same difference.
    const std::vector<double> flipped = coeffs(Eigen::Quaterniond(-q.coeffs()));
    const double* pf[] = {flipped.data()};
    EXPECT_LT((prior.tangentDifference(pf) - d).norm(), 1e-15);
  }
  // The tangent is half the rotation vector: a 0.2 rad turn is a difference of norm 0.1.
  const std::vector<double> turned = coeffs(rotation(0.2, {1.0, 2.0, 2.0}) * q0);
  const double* pt[] = {turned.data()};
  EXPECT_NEAR(prior.tangentDifference(pt).norm(), 0.1, 1e-15);
  // And it inverts Plus: (q0 ⊞ d) ⊟ q0 = d.
  const Eigen::Vector3d d(0.3, -0.1, 0.45);
  std::vector<double> x(4);
  ASSERT_TRUE(manifold.Plus(q0.coeffs().data(), d.data(), x.data()));
  const double* p[] = {x.data()};
  EXPECT_LT((prior.tangentDifference(p) - d).norm(), 1e-14);
}

TEST(MarginalizationPriorFactor, QuaternionJacobiansMatchNumeric) {
  const Eigen::Quaterniond q0 = rotation(1.1, {0.2, 1.0, -0.4});
  Eigen::MatrixXd J0(3, 3);
  J0 << 2.0, 0.5, -1.0, 0.0, 3.0, 0.25, 0.0, 0.0, 1.5;
  const MarginalizationPriorFactor prior({block(Kind::kEigenQuaternion, q0.coeffs())}, J0, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(test::jacobiansMatchNumeric(prior, {coeffs(q0)}));  // at x0: the series branch
  EXPECT_TRUE(test::jacobiansMatchNumeric(prior, {coeffs(rotation(1e-7, {1.0, 0.0, 1.0}) * q0)}));
  EXPECT_TRUE(test::jacobiansMatchNumeric(prior, {coeffs(rotation(0.4, {1.0, 2.0, 3.0}) * q0)}));
  EXPECT_TRUE(test::jacobiansMatchNumeric(prior, {coeffs(rotation(2.9, {-1.0, 0.5, 0.0}) * q0)}));
  // The other sign of the same rotation (q q0^-1 has w < 0 before it is flipped).
  EXPECT_TRUE(
      test::jacobiansMatchNumeric(prior, {coeffs(Eigen::Quaterniond(-(rotation(0.4, {1.0, 2.0, 3.0}) * q0).coeffs()))}));
}

TEST(MarginalizationPriorFactor, MixedBlocksWithFewerRowsThanTangent) {
  // Rank 4 of a 3 + 3 + 2 tangent: the prior of a rank-deficient Schur complement.
  const Eigen::Vector3d p0(6378137.0, -12.0, 4.0);
  const Eigen::Quaterniond q0 = rotation(0.3, {0.0, 1.0, 1.0});
  const Eigen::Vector2d a0(3.5, -7.25);
  Eigen::MatrixXd J0(4, 8);
  J0 << 1.0, 0.2, 0.0, 5.0, -1.0, 0.0, 0.3, 0.0,   //
      0.0, 2.0, 0.1, 0.0, 4.0, 1.0, 0.0, -0.7,     //
      0.0, 0.0, 3.0, 1.0, 0.0, 6.0, 0.2, 0.0,      //
      0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0;
  const Eigen::Vector4d r0(0.1, -0.2, 0.3, -0.4);
  const MarginalizationPriorFactor prior(
      {block(Kind::kEuclidean, p0), block(Kind::kEigenQuaternion, q0.coeffs()), block(Kind::kEuclidean, a0)}, J0, r0);
  ASSERT_EQ(prior.num_residuals(), 4);
  ASSERT_EQ(prior.parameter_block_sizes(), (std::vector<int32_t>{3, 4, 2}));
  // At x0 the residual is r0.
  const std::vector<double> at = test::evaluateResiduals(prior, {{p0[0], p0[1], p0[2]}, coeffs(q0), {a0[0], a0[1]}});
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(at[k], r0[k], 1e-15);
  EXPECT_TRUE(test::jacobiansMatchNumeric(
      prior, {{p0[0] + 0.7, p0[1] - 0.2, p0[2]}, coeffs(rotation(0.05, {1.0, 0.0, 0.0}) * q0), {a0[0] + 2.0, a0[1]}}));
}

TEST(MarginalizationPriorFactor, SolveLandsOnPlusOfTheMinimum) {
  // J0 square and invertible: the minimum is dx = -J0^-1 r0, i.e. x = x0 ⊞ dx on each block.
  const Eigen::Quaterniond q0 = rotation(0.8, {1.0, 0.0, -1.0});
  const Eigen::Vector2d a0(1.0, 2.0);
  Eigen::MatrixXd J0 = Eigen::MatrixXd::Identity(5, 5);
  J0(0, 3) = 0.5;
  J0(4, 1) = -2.0;
  Eigen::VectorXd r0(5);
  r0 << 0.1, -0.3, 0.2, 1.5, -0.5;
  const Eigen::VectorXd dx = -J0.lu().solve(r0);
  auto* prior =
      new MarginalizationPriorFactor({block(Kind::kEigenQuaternion, q0.coeffs()), block(Kind::kEuclidean, a0)}, J0, r0);

  Eigen::Quaterniond q = rotation(0.5, {0.0, 1.0, 0.0}) * q0;
  Eigen::Vector2d a = a0;
  ceres::Problem problem;
  problem.AddResidualBlock(prior, nullptr, q.coeffs().data(), a.data());
  problem.SetManifold(q.coeffs().data(), new ceres::EigenQuaternionManifold);
  ceres::Solver::Options options;
  options.function_tolerance = options.gradient_tolerance = options.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();

  Eigen::Quaterniond expected;
  ceres::EigenQuaternionManifold().Plus(q0.coeffs().data(), dx.data(), expected.coeffs().data());
  EXPECT_LT(expected.angularDistance(q), 1e-10);
  EXPECT_LT((a - (a0 + dx.tail<2>())).norm(), 1e-10);
}

TEST(MarginalizationPriorFactor, RejectsBadInput) {
  const Eigen::Vector2d x0(1.0, 2.0);
  EXPECT_THROW(MarginalizationPriorFactor({}, Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d::Zero()), Error);
  EXPECT_THROW(MarginalizationPriorFactor({block(Kind::kEuclidean, x0)}, Eigen::MatrixXd::Identity(2, 3),
                                          Eigen::Vector2d::Zero()),
               Error);
  EXPECT_THROW(MarginalizationPriorFactor({block(Kind::kEuclidean, x0)}, Eigen::MatrixXd::Identity(2, 2),
                                          Eigen::Vector3d::Zero()),
               Error);
  EXPECT_THROW(MarginalizationPriorFactor({block(Kind::kEuclidean, x0)}, Eigen::MatrixXd(0, 2), Eigen::VectorXd(0)),
               Error);
  Eigen::MatrixXd withNan = Eigen::MatrixXd::Identity(2, 2);
  withNan(0, 1) = std::nan("");
  EXPECT_THROW(MarginalizationPriorFactor({block(Kind::kEuclidean, x0)}, withNan, Eigen::Vector2d::Zero()), Error);
  EXPECT_THROW(MarginalizationPriorFactor({block(Kind::kEigenQuaternion, Eigen::Vector4d(0.0, 0.0, 0.0, 2.0))},
                                          Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
               Error);
  EXPECT_THROW(MarginalizationPriorFactor({block(Kind::kEigenQuaternion, x0)}, Eigen::Matrix3d::Identity(),
                                          Eigen::Vector3d::Zero()),
               Error);
}

}  // namespace
}  // namespace slipguard::factors
