#pragma once
// Schur-complement marginalisation of parameter blocks out of a ceres::Problem, for the sliding
// window: the information the removed blocks' residuals carried about the blocks that stay becomes
// one linear prior (factors/marginalization_prior_factor.h) on those blocks.
//
// Linearise the residual blocks R that touch the marginalised blocks m at the current values x0,
// in the tangent spaces (ceres::Problem::Evaluate, with the robust losses applied as in a solve):
//   r(x0 ⊞ [dm; dk]) ≈ r + Jm dm + Jk dk,     H = J^T J,  b = J^T r   over [m | k],
// where k are the other blocks those residuals touch. Minimising 1/2 |r + J d|^2 over dm leaves
//   1/2 dk^T H* dk + b*^T dk + const,   H* = Hkk - Hkm Hmm^+ Hmk,   b* = bk - Hkm Hmm^+ bm,
// and with H* = V L V^T (eigenvalues above the tolerance only) that is 1/2 |J0 dk + r0|^2 + const,
//   J0 = L^1/2 V^T,   r0 = L^-1/2 V^T b*.
// Hmm^+ is the pseudo-inverse over the same tolerance: a marginalised direction no residual sees
// (a gauge freedom) is dropped instead of dividing by zero; for positive semi-definite H the range
// of Hmk lies in that of Hmm, so this is still the exact marginal. The prior's rows = rank of H*.
#include "factors/marginalization_prior_factor.h"

#include <Eigen/Core>

#include <ceres/problem.h>

#include <vector>

namespace slipguard::graph {

struct MarginalizationOptions {
  /// Eigenvalues of Hmm and H* at or below relativeTolerance * (largest diagonal entry of H) count
  /// as zero. Rounding in J^T J and in the Schur complement leaves a truly unobserved direction at
  /// ~1e-15 of that scale; 1e-12 keeps information up to 1e12 times weaker than the strongest,
  /// which is about what a double-precision solve of the kept states can still resolve.
  double relativeTolerance = 1e-12;
};

struct MarginalizationPrior {
  std::vector<double*> keptBlocks;  // the blocks the prior is on, as the residual blocks first name them
  std::vector<factors::MarginalizationPriorFactor::Block> blocks;  // their kind and x0
  Eigen::MatrixXd J0;               // rank x (tangent size of the kept blocks)
  Eigen::VectorXd r0;               // rank
  int marginalizedRank = 0;         // rank of Hmm (= the marginalised tangent size unless gauge-free)
  int marginalizedTangentSize = 0;

  /// No information is left for the kept blocks (none, or H* = 0): there is no prior to add.
  bool empty() const { return J0.rows() == 0; }
  /// A new cost function on keptBlocks; throws slipguard::Error when empty().
  factors::MarginalizationPriorFactor* createFactor() const;
};

/// Every residual block of `problem` that touches one of `blocks`, each once, in the problem's order.
std::vector<ceres::ResidualBlockId> residualBlocksTouching(const ceres::Problem& problem,
                                                           const std::vector<double*>& blocks);

/// Marginalises `marginalized` through `residualBlocks` (which must be exactly the residual blocks
/// that touch them) at the blocks' current values; the problem is not changed. Kept blocks must be
/// Euclidean or carry a ceres::EigenQuaternionManifold. Throws slipguard::Error on a block not in
/// the problem, a residual list that is not the touching set, or another manifold on a kept block.
/// A block held constant gets zero Jacobian columns from Problem::Evaluate: the prior is then
/// conditioned on its value and carries no information about it (right while it stays constant).
/// The caller then removes the marginalised blocks (ceres::Problem::RemoveParameterBlock removes
/// their residual blocks too) and adds the prior (addPrior).
MarginalizationPrior marginalize(ceres::Problem& problem, const std::vector<double*>& marginalized,
                                 const std::vector<ceres::ResidualBlockId>& residualBlocks,
                                 const MarginalizationOptions& options = {});

/// Adds prior.createFactor() on prior.keptBlocks; nullptr (and nothing added) when prior.empty().
ceres::ResidualBlockId addPrior(ceres::Problem& problem, const MarginalizationPrior& prior);

}  // namespace slipguard::graph
