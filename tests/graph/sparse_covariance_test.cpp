// The sparse covariance against ceres::Covariance on the small problem of small_problem.h
// (quaternion manifold, robust losses, a constant block), in two block orders: the same joint
// covariance to 1e-9, the blocks in the tangent space; bad calls refused. On a chain (a time
// series with arcs) the time order's far pairs are solved, not approximated.
#include "slipguard/graph/sparse_covariance.h"

#include "slipguard/core/error.h"
#include "small_problem.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

namespace slipguard::graph {
namespace {

using test_problems::Fixture;

Eigen::MatrixXd ceresCovariance(ceres::Problem& problem, const std::vector<const double*>& blocks) {
  ceres::Covariance::Options o;
  o.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(o);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t a = 0; a < blocks.size(); ++a)
    for (std::size_t b = a; b < blocks.size(); ++b) pairs.emplace_back(blocks[a], blocks[b]);
  EXPECT_TRUE(covariance.Compute(pairs, &problem));
  Eigen::Index n = 0;
  for (const double* b : blocks) n += problem.ParameterBlockTangentSize(b);
  Eigen::MatrixXd C(n, n);
  EXPECT_TRUE(covariance.GetCovarianceMatrixInTangentSpace(blocks, C.data()));
  return C;
}

TEST(SparseCovariance, EqualsCeresCovariance) {
  for (const bool robust : {false, true}) {
    Fixture f(robust);
    const Eigen::MatrixXd expected = ceresCovariance(f.problem, {f.p, f.q, f.b1, f.b2});
    for (const std::vector<double*>& order : {std::vector<double*>{f.p, f.q, f.b1, f.b2}, std::vector<double*>{f.b2, f.q, f.b1, f.p}}) {
      const SparseCovariance covariance(f.problem, order);
      ASSERT_TRUE(covariance.ok());
      const Eigen::MatrixXd C = covariance.matrix({f.p, f.q, f.b1, f.b2});
      EXPECT_LT((C - expected).norm(), 1e-9 * expected.norm()) << "robust " << robust;
      EXPECT_LT((covariance.block(f.q, f.b1) - expected.block(3, 6, 3, 3)).norm(), 1e-9 * expected.norm());
      EXPECT_LT((covariance.block(f.q, f.q) - expected.block(3, 3, 3, 3)).norm(), 1e-9 * expected.norm());
    }
  }
}

TEST(SparseCovariance, RefusesBadOrdersAndBlocks) {
  Fixture f(false);
  EXPECT_THROW(SparseCovariance(f.problem, {f.p, f.q, f.b1}), Error);  // b2 missing
  EXPECT_THROW(SparseCovariance(f.problem, {f.p, f.q, f.b1, f.b2, f.p}), Error);  // p twice
  const SparseCovariance covariance(f.problem, {f.p, f.q, f.b1, f.b2});
  EXPECT_THROW(covariance.matrix({f.fixed}), Error);  // constant: no column
}

// x_k, k = 0..n-1, a random walk observed with noise, plus "arcs" c_a each seen with two
// separate stretches of states: y = x_k + c_a. Far-apart states and arcs are then correlated
// although no factor joins them.
struct Chain {
  static constexpr int n = 60;
  double x[n] = {};
  double c[3] = {};
  ceres::Problem problem;
  Chain() {
    auto linear = [](std::vector<double> weights, double sigma) {
      const std::size_t blocks = weights.size();
      auto* f = new ceres::DynamicAutoDiffCostFunction<Linear>(new Linear{std::move(weights), sigma});
      for (std::size_t i = 0; i < blocks; ++i) f->AddParameterBlock(1);
      f->SetNumResiduals(1);
      return f;
    };
    for (int k = 0; k < n; ++k) problem.AddResidualBlock(linear({1.0}, 2.0), nullptr, &x[k]);
    for (int k = 1; k < n; ++k) problem.AddResidualBlock(linear({1.0, -1.0}, 0.3), nullptr, &x[k], &x[k - 1]);
    for (int k = 0; k < n; ++k) {
      const int a = k < 20 ? 0 : k < 40 ? 1 : 2;
      problem.AddResidualBlock(linear({1.0, 1.0}, 0.5), nullptr, &x[k], &c[a]);
      if (k >= 50) problem.AddResidualBlock(linear({1.0, 1.0}, 0.5), nullptr, &x[k], &c[0]);  // arc 0 again, late
    }
  }
  struct Linear {
    std::vector<double> w;
    double sigma;
    template <typename T>
    bool operator()(T const* const* p, T* r) const {
      r[0] = T(0.1);
      for (std::size_t i = 0; i < w.size(); ++i) r[0] += w[i] * p[i][0];
      r[0] /= sigma;
      return true;
    }
  };
};

TEST(SparseCovariance, FarPairsAreSolvedExactly) {
  Chain chain;
  std::vector<double*> order;
  for (int k = 0; k < Chain::n; ++k) {
    order.push_back(&chain.x[k]);
    if (k == 19) order.push_back(&chain.c[1]);
  }
  order.push_back(&chain.c[0]);
  order.push_back(&chain.c[2]);
  const SparseCovariance covariance(chain.problem, order);
  ASSERT_TRUE(covariance.ok());
  const std::vector<const double*> wanted = {&chain.x[0], &chain.x[30], &chain.x[59], &chain.c[0], &chain.c[1], &chain.c[2]};
  const Eigen::MatrixXd expected = ceresCovariance(chain.problem, wanted);
  EXPECT_LT((covariance.matrix(wanted) - expected).norm(), 1e-9 * expected.norm());
  EXPECT_GT(covariance.solvedColumns(), 0);  // x_0 with x_59 is off the pattern
}

}  // namespace
}  // namespace slipguard::graph
