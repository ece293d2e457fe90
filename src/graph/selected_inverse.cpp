#include "slipguard/graph/selected_inverse.h"

#include "slipguard/core/error.h"

#include <algorithm>

namespace slipguard::graph {

SelectedInverse::SelectedInverse(const Eigen::SparseMatrix<double>& H, double minPivotRatio) : n_(H.rows()) {
  if (H.rows() != H.cols()) throw Error("selected inverse: the matrix is not square");
  factor_.compute(H);
  if (factor_.info() != Eigen::Success) return;
  const Eigen::VectorXd& D = factor_.vectorD();
  const Eigen::VectorXd Hdiag = H.diagonal();
  for (Eigen::Index j = 0; j < n_; ++j)
    if (!(Hdiag(j) > 0) || !(D(j) > minPivotRatio * Hdiag(j))) return;

  const auto& L = factor_.matrixL().nestedExpression();
  const int* Lp = L.outerIndexPtr();
  const int* Li = L.innerIndexPtr();
  const double* Lx = L.valuePtr();
  z_.assign(static_cast<std::size_t>(Lp[n_]), 0.0);
  diagonal_.assign(static_cast<std::size_t>(n_), 0.0);
  std::vector<int> position(static_cast<std::size_t>(n_), -1);  // row -> its place in the current column
  std::vector<double> sum;
  for (Eigen::Index j = n_ - 1; j >= 0; --j) {
    const int begin = Lp[j], count = Lp[j + 1] - Lp[j];
    for (int a = 0; a < count; ++a) position[static_cast<std::size_t>(Li[begin + a])] = a;
    sum.assign(static_cast<std::size_t>(count), 0.0);
    // sum[a] = sum_{k in S_j} L(k, j) Z(S[a], k), gathered column k by column k: the entries of
    // Z's column k below its diagonal serve both Z(r, k) (r > k) and, mirrored, Z(k, r).
    for (int a = 0; a < count; ++a) {
      const int k = Li[begin + a];
      const double lk = Lx[begin + a];
      sum[static_cast<std::size_t>(a)] += lk * diagonal_[static_cast<std::size_t>(k)];
      for (int q = Lp[k]; q < Lp[k + 1]; ++q) {
        const int b = position[static_cast<std::size_t>(Li[q])];
        if (b < 0) continue;
        sum[static_cast<std::size_t>(b)] += lk * z_[static_cast<std::size_t>(q)];
        sum[static_cast<std::size_t>(a)] += Lx[begin + b] * z_[static_cast<std::size_t>(q)];
      }
    }
    double zjj = 1.0 / D(j);
    for (int a = 0; a < count; ++a) {
      const double zij = -sum[static_cast<std::size_t>(a)];
      z_[static_cast<std::size_t>(begin + a)] = zij;
      zjj -= Lx[begin + a] * zij;
      position[static_cast<std::size_t>(Li[begin + a])] = -1;
    }
    diagonal_[static_cast<std::size_t>(j)] = zjj;
  }
  ok_ = true;
}

std::optional<double> SelectedInverse::entry(Eigen::Index i, Eigen::Index j) const {
  if (!ok_) throw Error("selected inverse: the matrix was not positive definite");
  if (i < 0 || j < 0 || i >= n_ || j >= n_) throw Error("selected inverse: index outside the matrix");
  if (i == j) return diagonal_[static_cast<std::size_t>(i)];
  if (i < j) std::swap(i, j);
  const auto& L = factor_.matrixL().nestedExpression();
  const int* rows = L.innerIndexPtr();
  const int* first = rows + L.outerIndexPtr()[j];
  const int* last = rows + L.outerIndexPtr()[j + 1];
  const int* it = std::lower_bound(first, last, static_cast<int>(i));  // rows ascend within a column
  if (it == last || *it != i) return std::nullopt;
  return z_[static_cast<std::size_t>(it - rows)];
}

Eigen::VectorXd SelectedInverse::column(Eigen::Index j) const {
  if (!ok_) throw Error("selected inverse: the matrix was not positive definite");
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n_);
  e(j) = 1.0;
  return factor_.solve(e);
}

}  // namespace slipguard::graph
