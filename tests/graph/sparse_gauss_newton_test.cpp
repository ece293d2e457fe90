// Gauss-Newton on the sparse normal equations: from beside the minimum of the small problem of
// small_problem.h (quaternion manifold, a constant block) to Ceres' own minimum, in any block
// order; a step that raises the cost hands the problem back at the values before it.
#include "slipguard/graph/sparse_gauss_newton.h"

#include "small_problem.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

namespace slipguard::graph {
namespace {

using test_problems::Fixture;

TEST(SparseGaussNewton, ReachesCeresMinimumThroughTheManifold) {
  Fixture reference(false);
  const double minimum = test_problems::solveToTheMinimum(reference);
  for (const bool reversed : {false, true}) {
    Fixture f(false);
    test_problems::placeBeside(reference, f);
    const std::vector<double*> order = reversed ? std::vector<double*>{f.b2, f.b1, f.q, f.p} : std::vector<double*>{f.p, f.q, f.b1, f.b2};
    const GaussNewtonRun run = sparseGaussNewton(f.problem, order, 1e-14, 50);
    EXPECT_TRUE(run.settled);
    EXPECT_FALSE(run.handedOver);
    EXPECT_GT(run.initialCost, minimum);
    EXPECT_NEAR(run.finalCost, minimum, 1e-9 * minimum);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(f.p[k], reference.p[k], 1e-8);
      EXPECT_NEAR(f.b1[k], reference.b1[k], 1e-8);
    }
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(f.q[k], reference.q[k], 1e-8);
    EXPECT_NEAR(Eigen::Map<const Eigen::Vector4d>(f.q).norm(), 1.0, 1e-12);
  }
}

// r = (x^2 - 4) / 0.1 from x = 0.01: the linearised step overshoots to x ~ 200.
struct Square {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = (x[0] * x[0] - 4.0) / 0.1;
    return true;
  }
};

TEST(SparseGaussNewton, HandsBackAStepThatRaisesTheCost) {
  double x = 0.01;
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Square, 1, 1>(new Square), nullptr, &x);
  const GaussNewtonRun run = sparseGaussNewton(problem, {&x}, 1e-9, 20);
  EXPECT_TRUE(run.handedOver);
  EXPECT_FALSE(run.settled);
  EXPECT_EQ(run.iterations, 0);
  EXPECT_EQ(x, 0.01);
  EXPECT_NEAR(run.finalCost, 0.5 * std::pow((0.01 * 0.01 - 4.0) / 0.1, 2), 1e-9);
}

}  // namespace
}  // namespace slipguard::graph
