// Selected inversion against the dense inverse: random sparse SPD matrices, banded (a time
// series) with random long couplings (arcs), well and badly conditioned; every entry on the
// factor's pattern and the full columns; a singular matrix refused.
#include "slipguard/graph/selected_inverse.h"

#include "slipguard/core/error.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>

namespace slipguard::graph {
namespace {

// A = B^T B + shift I, B with `band` diagonals and `couplings` random entries per row.
Eigen::SparseMatrix<double> randomSpd(int n, int band, int couplings, double shift, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> value(0.0, 1.0);
  std::uniform_int_distribution<int> column(0, n - 1);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - band); j <= i; ++j) t.emplace_back(i, j, value(rng));
    for (int c = 0; c < couplings; ++c) t.emplace_back(i, column(rng), value(rng));
  }
  Eigen::SparseMatrix<double> B(n, n);
  B.setFromTriplets(t.begin(), t.end());
  Eigen::SparseMatrix<double> A = B.transpose() * B;
  for (int i = 0; i < n; ++i) A.coeffRef(i, i) += shift;
  return A;
}

TEST(SelectedInverse, EqualsTheDenseInverseOnThePattern) {
  struct Case {
    int n, band, couplings;
    double shift;
  };
  for (const Case c : {Case{40, 2, 0, 1.0}, Case{120, 3, 1, 1e-2}, Case{200, 1, 2, 1e-6}, Case{60, 0, 3, 1.0}}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Eigen::SparseMatrix<double> A = randomSpd(c.n, c.band, c.couplings, c.shift, seed);
      const Eigen::MatrixXd dense = Eigen::MatrixXd(A);
      const Eigen::MatrixXd Z = dense.llt().solve(Eigen::MatrixXd::Identity(c.n, c.n));
      const SelectedInverse inverse(A.triangularView<Eigen::Upper>());
      ASSERT_TRUE(inverse.ok());
      const double scale = Z.cwiseAbs().maxCoeff();
      int onPattern = 0;
      for (int j = 0; j < c.n; ++j)
        for (int i = 0; i < c.n; ++i)
          if (const auto z = inverse.entry(i, j)) {
            ++onPattern;
            EXPECT_NEAR(*z, Z(i, j), 1e-9 * scale) << "n " << c.n << " seed " << seed << " (" << i << ", " << j << ")";
          }
      // The diagonal and every nonzero of A (below and above) are on the pattern.
      EXPECT_EQ(onPattern, c.n + 2 * inverse.patternSize());
      for (int k = 0; k < A.outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it) EXPECT_TRUE(inverse.entry(it.row(), it.col()));
      for (const int j : {0, c.n / 2, c.n - 1}) EXPECT_LT((inverse.column(j) - Z.col(j)).norm(), 1e-9 * Z.col(j).norm());
    }
  }
}

TEST(SelectedInverse, ABandedMatrixKeepsABandedPattern) {
  const Eigen::SparseMatrix<double> A = randomSpd(500, 1, 0, 1.0, 7);
  const SelectedInverse inverse(A.triangularView<Eigen::Upper>());
  ASSERT_TRUE(inverse.ok());
  EXPECT_EQ(inverse.patternSize(), 499);  // B^T B of a two-diagonal B: tridiagonal, no fill
  EXPECT_TRUE(inverse.entry(1, 0));
  EXPECT_FALSE(inverse.entry(2, 0));
  EXPECT_FALSE(inverse.entry(0, 10));
}

TEST(SelectedInverse, RefusesASingularMatrix) {
  // A direction no row constrains: the pivot collapses to rounding.
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(3, 1);
  v << 1, 1, 0;
  Eigen::MatrixXd dense = v * v.transpose();
  dense(2, 2) = 1.0;
  const Eigen::SparseMatrix<double> A = dense.sparseView();
  const SelectedInverse inverse(A.triangularView<Eigen::Upper>());
  EXPECT_FALSE(inverse.ok());
  EXPECT_THROW(inverse.entry(0, 0), Error);
  EXPECT_THROW(SelectedInverse(Eigen::SparseMatrix<double>(3, 2)), Error);
}

}  // namespace
}  // namespace slipguard::graph
