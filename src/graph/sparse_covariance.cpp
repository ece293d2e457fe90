#include "slipguard/graph/sparse_covariance.h"

#include "slipguard/core/error.h"
#include "slipguard/graph/session_problem.h"

#include <algorithm>

namespace slipguard::graph {

SparseCovariance::SparseCovariance(const ceres::Problem& problem, const std::vector<double*>& order) {
  SparseNormalEquations ne = sparseNormalEquations(problem, order);
  column_ = std::move(ne.column);
  inverse_ = std::make_unique<SelectedInverse>(ne.H);
}

Eigen::MatrixXd SparseCovariance::matrix(const std::vector<const double*>& blocks) const {
  if (!ok()) throw Error("sparse covariance: the information matrix is not positive definite");
  std::vector<Eigen::Index> columns;
  for (const double* b : blocks) {
    const auto it = column_.find(b);
    if (it == column_.end()) throw Error("sparse covariance: a block without a column (constant, or not in the order)");
    for (int i = 0; i < it->second.second; ++i) columns.push_back(it->second.first + i);
  }
  const Eigen::Index m = static_cast<Eigen::Index>(columns.size());
  Eigen::MatrixXd C(m, m);
  for (Eigen::Index c = 0; c < m; ++c) {
    bool onPattern = true;
    for (Eigen::Index r = c; r < m && onPattern; ++r) {
      const auto z = inverse_->entry(columns[static_cast<std::size_t>(r)], columns[static_cast<std::size_t>(c)]);
      if (z) C(r, c) = C(c, r) = *z;
      else onPattern = false;
    }
    if (onPattern) continue;
    const Eigen::VectorXd full = inverse_->column(columns[static_cast<std::size_t>(c)]);
    ++solved_;
    for (Eigen::Index r = c; r < m; ++r) C(r, c) = C(c, r) = full(columns[static_cast<std::size_t>(r)]);
  }
  return C;
}

Eigen::MatrixXd SparseCovariance::block(const double* a, const double* b) const {
  if (a == b) return matrix({a});
  const Eigen::MatrixXd C = matrix({a, b});
  const Eigen::Index na = column_.at(a).second;
  return C.block(0, na, na, C.cols() - na);
}

std::vector<double*> timeOrder(SessionProblem& problem, const std::map<int, int>& keepUntil) {
  ceres::Problem& p = problem.problem();
  std::vector<std::vector<double*>> arcsDue(problem.states().size());
  for (std::size_t i = 0; i < problem.arcs().size(); ++i) {
    const AmbiguityArc& arc = problem.arcs()[static_cast<int>(i)];
    int due = arc.lastEpoch;
    if (const auto it = keepUntil.find(static_cast<int>(i)); it != keepUntil.end()) due = std::max(due, it->second);
    due = std::min(due, static_cast<int>(problem.states().size()) - 1);
    arcsDue[static_cast<std::size_t>(std::max(due, 0))].push_back(problem.ambiguity(static_cast<int>(i)));
  }
  std::vector<double*> order;
  auto take = [&](double* b) {
    if (p.HasParameterBlock(b) && !p.IsParameterBlockConstant(b)) order.push_back(b);
  };
  for (std::size_t k = 0; k < problem.states().size(); ++k) {
    NavState& s = problem.states()[k];
    take(s.position);
    take(s.velocity);
    if (problem.hasImu()) take(s.attitude), take(s.bias);
    for (double* b : problem.atmosphere().blocks(static_cast<int>(k))) take(b);
    for (double* arc : arcsDue[k]) take(arc);
  }
  return order;
}

}  // namespace slipguard::graph
