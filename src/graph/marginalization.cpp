#include "slipguard/graph/marginalization.h"

#include "slipguard/core/error.h"

#include <Eigen/Eigenvalues>

#include <ceres/crs_matrix.h>
#include <ceres/manifold.h>

#include <set>
#include <string>

namespace slipguard::graph {
namespace {

using Kind = factors::MarginalizationPriorFactor::Kind;

Kind kindOf(const ceres::Problem& problem, const double* block) {
  const ceres::Manifold* manifold = problem.GetManifold(block);
  if (!manifold) return Kind::kEuclidean;
  if (dynamic_cast<const ceres::EigenQuaternionManifold*>(manifold)) return Kind::kEigenQuaternion;
  throw Error("marginalize: a kept parameter block has a manifold other than EigenQuaternionManifold (tangent " +
              std::to_string(manifold->TangentSize()) + " of " + std::to_string(manifold->AmbientSize()) + ")");
}

Eigen::MatrixXd dense(const ceres::CRSMatrix& crs) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int idx = crs.rows[i]; idx < crs.rows[i + 1]; ++idx) J(i, crs.cols[idx]) = crs.values[idx];
  return J;
}

// The eigenvectors of a symmetric S whose eigenvalues exceed tol, and those eigenvalues.
void positivePart(const Eigen::MatrixXd& S, double tol, Eigen::MatrixXd& V, Eigen::VectorXd& lambda) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (S + S.transpose()));
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < S.rows(); ++i)
    if (eigen.eigenvalues()[i] > tol) keep.push_back(i);
  V.resize(S.rows(), static_cast<Eigen::Index>(keep.size()));
  lambda.resize(static_cast<Eigen::Index>(keep.size()));
  for (std::size_t j = 0; j < keep.size(); ++j) {
    V.col(j) = eigen.eigenvectors().col(keep[j]);
    lambda[j] = eigen.eigenvalues()[keep[j]];
  }
}

void checkResidualBlocks(const ceres::Problem& problem, const std::vector<double*>& marginalized,
                         const std::vector<ceres::ResidualBlockId>& residualBlocks) {
  const std::vector<ceres::ResidualBlockId> touching = residualBlocksTouching(problem, marginalized);
  const std::set<ceres::ResidualBlockId> expected(touching.begin(), touching.end());
  const std::set<ceres::ResidualBlockId> given(residualBlocks.begin(), residualBlocks.end());
  if (given.size() != residualBlocks.size()) throw Error("marginalize: a residual block is listed twice");
  if (given != expected)
    throw Error("marginalize: " + std::to_string(residualBlocks.size()) + " residual blocks given, but " +
                std::to_string(touching.size()) +
                " touch the marginalised blocks; they must be the same (a missing one would lose its "
                "information, an extra one would be counted twice)");
}

}  // namespace

factors::MarginalizationPriorFactor* MarginalizationPrior::createFactor() const {
  if (empty()) throw Error("MarginalizationPrior: no information is left, there is no prior to create");
  return new factors::MarginalizationPriorFactor(blocks, J0, r0);
}

std::vector<ceres::ResidualBlockId> residualBlocksTouching(const ceres::Problem& problem,
                                                           const std::vector<double*>& blocks) {
  std::set<ceres::ResidualBlockId> touching;
  for (double* block : blocks) {
    std::vector<ceres::ResidualBlockId> ids;
    problem.GetResidualBlocksForParameterBlock(block, &ids);
    touching.insert(ids.begin(), ids.end());
  }
  // In the problem's own order: the per-block lists come from hash sets (with fast removal), whose
  // order depends on addresses; the sums of the Schur complement would then differ in rounding
  // from run to run, and a decision near its threshold with them.
  std::vector<ceres::ResidualBlockId> all, out;
  problem.GetResidualBlocks(&all);
  for (auto id : all)
    if (touching.count(id)) out.push_back(id);
  return out;
}

MarginalizationPrior marginalize(ceres::Problem& problem, const std::vector<double*>& marginalized,
                                 const std::vector<ceres::ResidualBlockId>& residualBlocks,
                                 const MarginalizationOptions& options) {
  if (!(options.relativeTolerance >= 0.0)) throw Error("marginalize: the relative tolerance must be >= 0");
  const std::set<double*> marginalSet(marginalized.begin(), marginalized.end());
  if (marginalSet.size() != marginalized.size()) throw Error("marginalize: a parameter block is listed twice");
  for (double* block : marginalized)
    if (!problem.HasParameterBlock(block)) throw Error("marginalize: a parameter block is not in the problem");
  checkResidualBlocks(problem, marginalized, residualBlocks);

  MarginalizationPrior prior;
  for (double* block : marginalized) prior.marginalizedTangentSize += problem.ParameterBlockTangentSize(block);
  if (residualBlocks.empty()) return prior;

  // The kept blocks: every other block these residuals touch, in first-seen order.
  std::set<double*> keptSet;
  for (auto id : residualBlocks) {
    std::vector<double*> touched;
    problem.GetParameterBlocksForResidualBlock(id, &touched);
    for (double* block : touched)
      if (!marginalSet.count(block) && keptSet.insert(block).second) prior.keptBlocks.push_back(block);
  }
  std::vector<Kind> kinds;
  for (double* block : prior.keptBlocks) kinds.push_back(kindOf(problem, block));

  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = marginalized;
  evaluate.parameter_blocks.insert(evaluate.parameter_blocks.end(), prior.keptBlocks.begin(), prior.keptBlocks.end());
  evaluate.residual_blocks = residualBlocks;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  if (!problem.Evaluate(evaluate, nullptr, &residuals, nullptr, &jacobian))
    throw Error("marginalize: the residual blocks could not be evaluated at the current values");
  const Eigen::Index nm = prior.marginalizedTangentSize;
  Eigen::Index nk = 0;
  for (double* block : prior.keptBlocks) nk += problem.ParameterBlockTangentSize(block);
  if (jacobian.num_cols != nm + nk || jacobian.num_rows != static_cast<int>(residuals.size()))
    throw Error("marginalize: the Jacobian is " + std::to_string(jacobian.num_rows) + "x" +
                std::to_string(jacobian.num_cols) + ", expected " + std::to_string(residuals.size()) + "x" +
                std::to_string(nm + nk));
  const Eigen::MatrixXd J = dense(jacobian);
  const Eigen::Map<const Eigen::VectorXd> r(residuals.data(), static_cast<Eigen::Index>(residuals.size()));
  if (!J.allFinite() || !r.allFinite()) throw Error("marginalize: a residual or Jacobian is not finite");

  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::VectorXd b = J.transpose() * r;
  const double scale = H.rows() > 0 ? H.diagonal().maxCoeff() : 0.0;
  if (!(scale > 0.0)) return prior;  // the residuals see nothing: no information to keep
  const double tol = options.relativeTolerance * scale;

  // Hmm^+ = Vm Lm^-1 Vm^T over the eigenvalues above tol.
  Eigen::MatrixXd Vm;
  Eigen::VectorXd lm;
  positivePart(H.topLeftCorner(nm, nm), tol, Vm, lm);
  prior.marginalizedRank = static_cast<int>(lm.size());
  if (nk == 0) return prior;  // nothing is kept: the information goes with the blocks
  const Eigen::MatrixXd VmT_Hmk = Vm.transpose() * H.topRightCorner(nm, nk);
  const Eigen::VectorXd VmT_bm = Vm.transpose() * b.head(nm);
  const Eigen::MatrixXd Lm_inv = lm.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd Hs = H.bottomRightCorner(nk, nk) - VmT_Hmk.transpose() * Lm_inv * VmT_Hmk;
  const Eigen::VectorXd bs = b.tail(nk) - VmT_Hmk.transpose() * (Lm_inv * VmT_bm);

  Eigen::MatrixXd V;
  Eigen::VectorXd lambda;
  positivePart(Hs, tol, V, lambda);
  if (lambda.size() == 0) return prior;
  const Eigen::VectorXd sqrtLambda = lambda.cwiseSqrt();
  prior.J0 = sqrtLambda.asDiagonal() * V.transpose();
  prior.r0 = sqrtLambda.cwiseInverse().asDiagonal() * (V.transpose() * bs);
  for (std::size_t i = 0; i < prior.keptBlocks.size(); ++i) {
    const int size = problem.ParameterBlockSize(prior.keptBlocks[i]);
    prior.blocks.push_back({kinds[i], Eigen::Map<const Eigen::VectorXd>(prior.keptBlocks[i], size)});
  }
  return prior;
}

ceres::ResidualBlockId addPrior(ceres::Problem& problem, const MarginalizationPrior& prior) {
  if (prior.empty()) return nullptr;
  return problem.AddResidualBlock(prior.createFactor(), nullptr, prior.keptBlocks);
}

}  // namespace slipguard::graph
