// The dense normal equations built block by block against Ceres' own Problem::Evaluate (the CRS
// Jacobian, residuals and cost) on a small problem with a quaternion manifold, robust losses, a
// constant block and blocks listed out of the residuals' order; the step applied through the
// manifold; bad calls refused.
#include "slipguard/graph/normal_equations.h"

#include "small_problem.h"
#include "slipguard/core/error.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <random>

namespace slipguard::graph {
namespace {

using test_problems::Fixture;

TEST(NormalEquations, EqualCeresJacobianProducts) {
  for (const bool robust : {false, true}) {
    Fixture f(robust);
    // Columns in an order of our own (not the residuals'): b2, q, p, b1.
    const BlockLayout layout(f.problem, {f.b2, f.q, f.p, f.b1});
    EXPECT_EQ(layout.size, 3 + 3 + 3 + 3);
    const NormalEquations ne = normalEquations(f.problem, layout);

    ceres::Problem::EvaluateOptions o;
    o.parameter_blocks = layout.blocks;
    o.apply_loss_function = true;
    double cost = 0.0;
    std::vector<double> r;
    ceres::CRSMatrix crs;
    ASSERT_TRUE(f.problem.Evaluate(o, &cost, &r, nullptr, &crs));
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int i = 0; i < crs.num_rows; ++i)
      for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
    const Eigen::Map<const Eigen::VectorXd> residuals(r.data(), static_cast<Eigen::Index>(r.size()));
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * residuals;
    EXPECT_NEAR(ne.cost, cost, 1e-12 * cost) << "robust " << robust;
    EXPECT_LT((ne.H - H).norm(), 1e-12 * H.norm()) << "robust " << robust;
    EXPECT_LT((ne.g - g).norm(), 1e-12 * g.norm()) << "robust " << robust;
    EXPECT_EQ((ne.H - ne.H.transpose()).norm(), 0.0);
  }
}

TEST(NormalEquations, BuilderFollowsTheValues) {
  Fixture f(true);
  const BlockLayout layout(f.problem, {f.p, f.q, f.b1, f.b2});
  const NormalEquationsBuilder builder(f.problem, layout);
  const double before = builder.build().cost;
  f.p[0] += 0.3;
  const NormalEquations moved = builder.build();
  EXPECT_NE(moved.cost, before);
  EXPECT_LT((moved.H - normalEquations(f.problem, layout).H).norm(), 1e-15 * moved.H.norm());
}

TEST(NormalEquations, GaussNewtonStepsThroughTheManifold) {
  // Ceres' minimum, then Gauss-Newton on these equations from 2 cm and 0.6 deg beside it (the
  // window's regime): back to the same minimum, the attitude a unit quaternion throughout.
  Fixture g(false);
  const double minimum = test_problems::solveToTheMinimum(g);
  Fixture f(false);
  test_problems::placeBeside(g, f);
  const BlockLayout layout(f.problem, {f.p, f.q, f.b1, f.b2});
  for (int i = 0; i < 8; ++i) {
    const NormalEquations ne = normalEquations(f.problem, layout);
    applyStep(f.problem, layout, -ne.H.llt().solve(ne.g));
  }
  EXPECT_NEAR(Eigen::Vector4d(f.q[0], f.q[1], f.q[2], f.q[3]).norm(), 1.0, 1e-14);
  EXPECT_NEAR(normalEquations(f.problem, layout).cost, minimum, 1e-12 * minimum);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(f.p[k], g.p[k], 1e-9);
    EXPECT_NEAR(f.b1[k], g.b1[k], 1e-9);
  }
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(std::abs(f.q[k]), std::abs(g.q[k]), 1e-9);
}

TEST(NormalEquations, RefusesBlocksOutsideTheLayout) {
  Fixture f(false);
  EXPECT_THROW(BlockLayout(f.problem, {f.p, f.p}), Error);
  EXPECT_THROW(normalEquations(f.problem, BlockLayout(f.problem, {f.p, f.q, f.b1})), Error);  // b2 missing
}

}  // namespace
}  // namespace slipguard::graph
