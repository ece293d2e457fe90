#pragma once
// The normal equations of a ceres::Problem at its current values: H = J^T J (upper triangle),
// g = J^T r and the cost (1/2 chi^2 after the robust losses, as Ceres applies them), columns in
// the caller's order of the non-constant parameter blocks, in their tangent spaces.
//
// A Gauss-Newton run assembles them again at every step on the same factors, so the builder
// gathers what does not change once: each residual block's parameter blocks and columns, the
// pattern of H (a band in a time order: sparse_covariance.h's timeOrder) and, for every pair of
// blocks a residual block couples, where their product lands in H's compressed columns. A step
// then evaluates the residual blocks (residual_blocks.h) and adds into H's values in place: no
// hash look-up, no triplets, no allocation.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <ceres/problem.h>

#include "slipguard/graph/residual_blocks.h"

#include <unordered_map>
#include <utility>
#include <vector>

namespace slipguard::graph {

struct SparseNormalEquations {
  Eigen::SparseMatrix<double> H;  // upper triangle
  Eigen::VectorXd g;
  double cost = 0.0;
  std::unordered_map<const double*, std::pair<Eigen::Index, int>> column;  // block -> (first column, tangent size)
};

class SparseNormalEquationsBuilder {
 public:
  /// `order`: the problem's non-constant parameter blocks, each once (constant blocks get no
  /// column). Throws slipguard::Error when a block is listed twice, a constant block is listed,
  /// or a residual block touches a non-constant block not listed. The problem's residual blocks
  /// and their constant blocks must not change while the builder is used.
  SparseNormalEquationsBuilder(const ceres::Problem& problem, const std::vector<double*>& order);

  /// Assembles at the problem's current values. Throws slipguard::Error when a residual block
  /// cannot be evaluated there.
  const SparseNormalEquations& evaluate();
  const SparseNormalEquations& current() const { return out_; }  // zero before the first evaluate()
  /// The last assembly, moved out (the builder is done with).
  SparseNormalEquations take() && { return std::move(out_); }

  /// The columns (the order given).
  const BlockLayout& layout() const { return layout_; }

 private:
  BlockLayout layout_;
  ResidualBlocks blocks_;
  SparseNormalEquations out_;
  std::vector<int> pairOf_;  // per pair of a residual block's terms, in evaluate()'s order: the block pair
  std::vector<int> starts_;  // per block pair, per column of its later block: H's value index of its first row
  std::vector<std::size_t> startsOf_;  // per block pair: its first entry in starts_
};

/// One assembly (a builder used once).
SparseNormalEquations sparseNormalEquations(const ceres::Problem& problem, const std::vector<double*>& order);

}  // namespace slipguard::graph
