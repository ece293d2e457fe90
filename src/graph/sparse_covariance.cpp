#include "slipguard/graph/sparse_covariance.h"

#include "slipguard/core/error.h"
#include "slipguard/graph/session_problem.h"

#include <ceres/cost_function.h>

#include <algorithm>
#include <cstdint>

namespace slipguard::graph {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// H's upper triangle as dense blocks per pair of parameter blocks (lower index first): the
// session's millions of one-row DD factors add into a few thousand blocks, not into triplets.
class BlockAccumulator {
 public:
  void add(int lo, int hi, const Eigen::Ref<const RowMajor>& jlo, const Eigen::Ref<const RowMajor>& jhi) {
    const std::uint64_t key = (static_cast<std::uint64_t>(lo) << 32) | static_cast<std::uint32_t>(hi);
    auto [it, inserted] = index_.emplace(key, entries_.size());
    if (inserted) entries_.push_back({lo, hi, Eigen::MatrixXd::Zero(jlo.cols(), jhi.cols())});
    entries_[it->second].value.noalias() += jlo.transpose() * jhi;
  }
  Eigen::SparseMatrix<double> upperTriangle(const std::vector<Eigen::Index>& first, Eigen::Index size) const {
    std::vector<Eigen::Triplet<double>> triplets;
    for (const auto& e : entries_)
      for (Eigen::Index c = 0; c < e.value.cols(); ++c)
        for (Eigen::Index r = 0; r < e.value.rows(); ++r) {
          const Eigen::Index row = first[static_cast<std::size_t>(e.lo)] + r, col = first[static_cast<std::size_t>(e.hi)] + c;
          if (row <= col) triplets.emplace_back(static_cast<int>(row), static_cast<int>(col), e.value(r, c));
        }
    Eigen::SparseMatrix<double> H(size, size);
    H.setFromTriplets(triplets.begin(), triplets.end());
    return H;
  }

 private:
  struct Entry {
    int lo, hi;
    Eigen::MatrixXd value;
  };
  std::unordered_map<std::uint64_t, std::size_t> index_;
  std::vector<Entry> entries_;
};

}  // namespace

SparseNormalEquations sparseNormalEquations(const ceres::Problem& problem, const std::vector<double*>& order) {
  SparseNormalEquations out;
  std::unordered_map<const double*, int> blockIndex;
  std::vector<Eigen::Index> first;
  Eigen::Index size = 0;
  for (double* b : order) {
    if (!blockIndex.emplace(b, static_cast<int>(first.size())).second)
      throw Error("sparse normal equations: a parameter block is listed twice");
    const int width = problem.ParameterBlockTangentSize(b);
    out.column[b] = {size, width};
    first.push_back(size);
    size += width;
  }
  out.g = Eigen::VectorXd::Zero(size);
  BlockAccumulator H;
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  std::vector<double*> touched;
  std::vector<double> scratch;
  std::vector<double*> pointers;
  std::vector<int> at, width;
  for (const auto id : ids) {
    problem.GetParameterBlocksForResidualBlock(id, &touched);
    const int rows = problem.GetCostFunctionForResidualBlock(id)->num_residuals();
    at.clear();
    width.clear();
    std::size_t need = static_cast<std::size_t>(rows);
    for (double* b : touched) {
      if (problem.IsParameterBlockConstant(b)) {
        at.push_back(-1);
        width.push_back(0);
        continue;
      }
      const auto it = blockIndex.find(b);
      if (it == blockIndex.end()) throw Error("sparse normal equations: a residual block touches a block not in the order");
      at.push_back(it->second);
      width.push_back(problem.ParameterBlockTangentSize(b));
      need += static_cast<std::size_t>(rows * width.back());
    }
    scratch.resize(std::max(scratch.size(), need));
    pointers.assign(touched.size(), nullptr);
    double* next = scratch.data() + rows;
    for (std::size_t k = 0; k < touched.size(); ++k)
      if (at[k] >= 0) pointers[k] = next, next += rows * width[k];
    double cost = 0.0;
    if (!problem.EvaluateResidualBlock(id, true, &cost, scratch.data(), pointers.data()))
      throw Error("sparse normal equations: a residual block could not be evaluated at the current values");
    out.cost += cost;
    const Eigen::Map<const Eigen::VectorXd> residuals(scratch.data(), rows);
    for (std::size_t a = 0; a < touched.size(); ++a) {
      if (at[a] < 0) continue;
      const Eigen::Map<const RowMajor> ja(pointers[a], rows, width[a]);
      out.g.segment(first[static_cast<std::size_t>(at[a])], width[a]).noalias() += ja.transpose() * residuals;
      for (std::size_t b = 0; b < touched.size(); ++b) {
        if (at[b] < 0 || at[b] < at[a] || (at[b] == at[a] && b != a)) continue;  // each pair once, upper
        const Eigen::Map<const RowMajor> jb(pointers[b], rows, width[b]);
        H.add(at[a], at[b], ja, jb);
      }
    }
  }
  out.H = H.upperTriangle(first, size);
  return out;
}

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
    for (double* arc : arcsDue[k]) take(arc);
  }
  return order;
}

}  // namespace slipguard::graph
