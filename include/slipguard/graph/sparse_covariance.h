#pragma once
// Marginal covariances of a ceres::Problem's parameter blocks at its current values, in their
// tangent spaces and with the robust losses applied (as ceres::Covariance gives them), from the
// sparse information matrix H = J^T J: assembled block by block in the caller's elimination
// order, factorised once (sparse LDL^T), and selected-inverted (selected_inverse.h).
//
// What the batch asks for (each epoch's position, the arcs around a slip, every arc's
// ambiguity) then costs the factor's pattern, which a time ordering keeps a bounded band
// (timeOrder below), instead of one solve over the whole factor per wanted column, which made
// ceres::Covariance grow with the square of the session. Entries off the pattern are still
// exact: their columns are solved (counted in solvedColumns()).
#include "slipguard/graph/selected_inverse.h"
#include "slipguard/graph/sparse_normal_equations.h"

#include <Eigen/Core>

#include <ceres/problem.h>

#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

namespace slipguard::graph {

class SessionProblem;

class SparseCovariance {
 public:
  /// `order`: the problem's non-constant parameter blocks in elimination order (each once;
  /// constant blocks get no column). Throws slipguard::Error as SparseNormalEquationsBuilder
  /// does (a block listed twice or constant, a non-constant block missing, a residual block
  /// that cannot be evaluated at the current values).
  SparseCovariance(const ceres::Problem& problem, const std::vector<double*>& order);

  /// False when H is not positive definite (a direction the factors leave free).
  bool ok() const { return inverse_->ok(); }
  /// The joint covariance of `blocks` (their tangent sizes, in this order).
  Eigen::MatrixXd matrix(const std::vector<const double*>& blocks) const;
  /// One block of it: Cov(a, b).
  Eigen::MatrixXd block(const double* a, const double* b) const;
  /// Columns that needed a full solve (pairs off the factor's pattern) so far.
  int solvedColumns() const { return solved_; }
  Eigen::Index patternSize() const { return inverse_->patternSize(); }

 private:
  std::unordered_map<const double*, std::pair<Eigen::Index, int>> column_;  // block -> (first column, tangent size)
  std::unique_ptr<SelectedInverse> inverse_;
  mutable int solved_ = 0;
};

/// The elimination order for a SessionProblem that keeps the factor a band in time: epoch by
/// epoch its state's blocks, and each arc after the state of its last epoch (at the end of its
/// life, so it is not coupled to every later state), or after the state of `keepUntil[arc]` if
/// that is later: arcs whose covariances with each other are wanted all stay past the last
/// start among them, and then every pair of them is on the factor's pattern (no solve).
/// Constant blocks are left out.
std::vector<double*> timeOrder(SessionProblem& problem, const std::map<int, int>& keepUntil = {});

}  // namespace slipguard::graph
