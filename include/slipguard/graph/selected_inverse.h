#pragma once
// Selected inversion (Takahashi, Fagan & Chin 1973): the entries of Z = H^-1 on the sparsity
// pattern of the Cholesky factor of H = L D L^T, without forming the dense inverse.
//
// Z = D^-1 L^-1 + (I - L^T) Z gives, column by column from the last,
//   Z(i, j) = -sum_{k in S_j} L(k, j) Z(i, k)   for i in S_j,
//   Z(j, j) = 1 / D(j) - sum_{k in S_j} L(k, j) Z(k, j),
// S_j the rows below the diagonal of L's column j. Every Z(i, k) these need lies on the pattern
// too (S_j minus its first row is inside the pattern of that row's column: the elimination
// tree), so the work is sum_j |S_j|^2: linear in the session length when the ordering keeps the
// elimination front bounded (graph/sparse_covariance.h orders by time), where the inverse's
// columns one by one (ceres::Covariance) cost the whole factor each.
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <optional>
#include <vector>

namespace slipguard::graph {

class SelectedInverse {
 public:
  using Factor = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>>;

  /// Factorises H (symmetric, its upper triangle read) in the given order. `ok()` is false when
  /// H is not positive definite to `minPivotRatio` (a pivot D(j) below this fraction of H(j, j):
  /// a direction the data does not determine).
  explicit SelectedInverse(const Eigen::SparseMatrix<double>& H, double minPivotRatio = 1e-12);

  bool ok() const { return ok_; }
  Eigen::Index size() const { return n_; }
  /// Z(i, j) if (i, j) lies on the factor's pattern (or i == j), else nullopt.
  std::optional<double> entry(Eigen::Index i, Eigen::Index j) const;
  /// Column j of H^-1 in full, by two triangular solves (any j, at the cost of the whole factor).
  Eigen::VectorXd column(Eigen::Index j) const;
  /// Nonzeros of L below the diagonal (the pattern the selected entries live on).
  Eigen::Index patternSize() const { return static_cast<Eigen::Index>(z_.size()); }

 private:
  Factor factor_;
  bool ok_ = false;
  Eigen::Index n_ = 0;
  std::vector<double> z_;         // Z below the diagonal, aligned with L's stored entries
  std::vector<double> diagonal_;  // Z(j, j)
};

}  // namespace slipguard::graph
