// The builder's H, g and cost against a dense assembly written out plainly here (every residual
// block's tangent-space Jacobian from Ceres, J^T J summed into a dense matrix), on the small
// problem of small_problem.h (quaternion manifold, robust losses, a constant block) with two
// more residual shapes (a constant block before a free one; three free blocks, as a DD carrier
// factor has), in two block orders, and again after the values move (the pattern gathered once
// stays right); H's row indices ascend in every column, as the sparse LDL^T needs.
#include "slipguard/graph/sparse_normal_equations.h"

#include "slipguard/core/error.h"
#include "small_problem.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

namespace slipguard::graph {
namespace {

using test_problems::Fixture;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Dense {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  double cost = 0;
};

Dense denseNormalEquations(const ceres::Problem& problem, const std::vector<double*>& order) {
  std::map<const double*, Eigen::Index> firstColumn;
  Eigen::Index n = 0;
  for (double* b : order) firstColumn[b] = n, n += problem.ParameterBlockTangentSize(b);
  Dense d{Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::Zero(n)};
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  for (const auto id : ids) {
    std::vector<double*> blocks;
    problem.GetParameterBlocksForResidualBlock(id, &blocks);
    const int rows = problem.GetCostFunctionForResidualBlock(id)->num_residuals();
    std::vector<RowMajor> jacobians;
    std::vector<double*> pointers;
    for (double* b : blocks) {
      jacobians.emplace_back(RowMajor::Zero(rows, problem.ParameterBlockTangentSize(b)));
      pointers.push_back(problem.IsParameterBlockConstant(b) ? nullptr : jacobians.back().data());
    }
    Eigen::VectorXd r(rows);
    double cost = 0;
    EXPECT_TRUE(problem.EvaluateResidualBlock(id, true, &cost, r.data(), pointers.data()));
    d.cost += cost;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, n);
    for (std::size_t k = 0; k < blocks.size(); ++k)
      if (pointers[k]) J.middleCols(firstColumn.at(blocks[k]), jacobians[k].cols()) = jacobians[k];
    d.H += J.transpose() * J;
    d.g += J.transpose() * r;
  }
  return d;
}

// r = (a + b - c - m) / s: three Euclidean blocks in one residual block.
struct Triple {
  Eigen::Vector3d m;
  template <typename T>
  bool operator()(const T* a, const T* b, const T* c, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = (a[k] + b[k] - c[k] - m[k]) / 0.5;
    return true;
  }
};

void addShapes(Fixture& f) {
  f.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<test_problems::Range, 1, 3, 3>(new test_problems::Range{9.0, 0.3}),
                             nullptr, f.fixed, f.b1);
  f.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Triple, 3, 3, 3, 3>(new Triple{Eigen::Vector3d(5.0, -7.0, 3.0)}),
                             new ceres::CauchyLoss(1.0), f.b2, f.p, f.b1);
}

void expectAscendingRows(const Eigen::SparseMatrix<double>& H) {
  for (Eigen::Index c = 0; c < H.outerSize(); ++c)
    for (int i = H.outerIndexPtr()[c] + 1; i < H.outerIndexPtr()[c + 1]; ++i)
      EXPECT_LT(H.innerIndexPtr()[i - 1], H.innerIndexPtr()[i]) << "column " << c;
}

void expectEqual(const SparseNormalEquations& ne, const Dense& d) {
  const Eigen::MatrixXd upper = Eigen::MatrixXd(ne.H);
  const Eigen::MatrixXd expected = d.H.triangularView<Eigen::Upper>();
  EXPECT_LT((upper - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((ne.g - d.g).norm(), 1e-12 * d.g.norm());
  EXPECT_NEAR(ne.cost, d.cost, 1e-12 * d.cost);
}

TEST(SparseNormalEquations, EqualTheDenseAssemblyAtEveryStep) {
  for (const bool robust : {false, true}) {
    Fixture f(robust);
    addShapes(f);
    for (const std::vector<double*>& order :
         {std::vector<double*>{f.p, f.q, f.b1, f.b2}, std::vector<double*>{f.b2, f.q, f.b1, f.p}}) {
      SparseNormalEquationsBuilder builder(f.problem, order);
      expectEqual(builder.evaluate(), denseNormalEquations(f.problem, order));
      expectAscendingRows(builder.current().H);
      f.p[0] += 0.3, f.b1[2] -= 0.2;  // new values, the same factors
      expectEqual(builder.evaluate(), denseNormalEquations(f.problem, order));
      EXPECT_EQ(builder.current().column.at(order[1]).second, 3);  // the quaternion's tangent size
    }
  }
}

TEST(SparseNormalEquations, RefuseBadOrders) {
  Fixture f(false);
  EXPECT_THROW(SparseNormalEquationsBuilder(f.problem, {f.p, f.q, f.b1}), Error);  // b2 missing
  EXPECT_THROW(SparseNormalEquationsBuilder(f.problem, {f.p, f.q, f.b1, f.b2, f.p}), Error);  // p twice
  EXPECT_THROW(SparseNormalEquationsBuilder(f.problem, {f.p, f.q, f.b1, f.b2, f.fixed}), Error);  // constant
}

}  // namespace
}  // namespace slipguard::graph
