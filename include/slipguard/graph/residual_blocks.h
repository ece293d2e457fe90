#pragma once
// A ceres::Problem's residual blocks in a column layout, for assembling normal equations by
// hand (normal_equations.h dense, sparse_normal_equations.h sparse): each residual block's
// non-constant parameter blocks and their columns are gathered once; evaluate() then runs
// through the blocks at the problem's current values (ceres::Problem::EvaluateResidualBlock:
// robust losses applied, Jacobians in the tangent spaces) and hands each one's residuals and
// Jacobians to the caller, from one scratch buffer (no allocation per block).
#include <Eigen/Core>

#include <ceres/problem.h>

#include <functional>
#include <unordered_map>
#include <vector>

namespace slipguard::graph {

/// The columns: `blocks` in order (every non-constant block of the problem, each once), each
/// at the running sum of the tangent sizes before it.
struct BlockLayout {
  std::vector<double*> blocks;
  std::unordered_map<const double*, Eigen::Index> offset;
  Eigen::Index size = 0;

  BlockLayout() = default;
  /// Throws slipguard::Error when a block is listed twice.
  BlockLayout(const ceres::Problem& problem, std::vector<double*> blocks);
};

class ResidualBlocks {
 public:
  struct Term {      // a non-constant parameter block of a residual block
    int slot;        // its place among the residual block's parameter blocks
    int block;       // its place in the layout's blocks
    Eigen::Index column;
    int width;       // tangent size
  };
  struct Residual {
    ceres::ResidualBlockId id;
    int rows, parameterCount;
    std::size_t firstTerm, termCount;
  };
  /// visit(residual, its residuals (rows), the Jacobian of each of its terms (rows x width, row-major)).
  using Visit = std::function<void(const Residual&, const double*, const double* const*)>;

  /// Valid while the problem's residual blocks and constant blocks stay the same. Throws
  /// slipguard::Error when a residual block touches a non-constant block not in the layout.
  ResidualBlocks(const ceres::Problem& problem, const BlockLayout& layout);

  const std::vector<Residual>& residuals() const { return residuals_; }
  const Term* termsOf(const Residual& r) const { return terms_.data() + r.firstTerm; }
  std::size_t termCount() const { return terms_.size(); }

  /// Every residual block at the current values, in the order of residuals(); returns the
  /// total cost (1/2 chi^2 after the losses). Throws slipguard::Error when one cannot be evaluated.
  double evaluate(const Visit& visit) const;

 private:
  const ceres::Problem& problem_;
  std::vector<Residual> residuals_;
  std::vector<Term> terms_;
  mutable std::vector<double> scratch_;  // one block's residuals, then its terms' Jacobians
  mutable std::vector<double*> slots_;
  mutable std::vector<const double*> jacobians_;
};

}  // namespace slipguard::graph
