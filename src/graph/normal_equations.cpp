#include "slipguard/graph/normal_equations.h"

#include "slipguard/core/error.h"

#include <ceres/cost_function.h>
#include <ceres/manifold.h>


namespace slipguard::graph {

BlockLayout::BlockLayout(const ceres::Problem& problem, std::vector<double*> blocksIn) : blocks(std::move(blocksIn)) {
  for (double* b : blocks) {
    if (!offset.emplace(b, size).second) throw Error("normal equations: a parameter block is listed twice");
    size += problem.ParameterBlockTangentSize(b);
  }
}

NormalEquationsBuilder::NormalEquationsBuilder(const ceres::Problem& problem, const BlockLayout& layout)
    : problem_(problem), size_(layout.size) {
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  std::vector<double*> touched;
  terms_.reserve(ids.size());
  for (const auto id : ids) {
    Term t;
    t.id = id;
    t.residuals = problem.GetCostFunctionForResidualBlock(id)->num_residuals();
    problem.GetParameterBlocksForResidualBlock(id, &touched);
    for (double* b : touched) {
      if (problem.IsParameterBlockConstant(b)) {
        t.at.push_back(-1);
        t.width.push_back(0);
        continue;
      }
      const auto it = layout.offset.find(b);
      if (it == layout.offset.end()) throw Error("normal equations: a residual block touches a block not in the layout");
      t.at.push_back(it->second);
      t.width.push_back(problem.ParameterBlockTangentSize(b));
    }
    terms_.push_back(std::move(t));
  }
}

// H += j^T j and g += j^T r for a residual block of one row (j: its row, block by block).
void NormalEquationsBuilder::addRankOne(NormalEquations& ne, const Term& t, const std::vector<double*>& rows,
                                        double residual) {
  double* H = ne.H.data();
  const Eigen::Index ld = ne.H.rows();
  for (std::size_t a = 0; a < t.at.size(); ++a) {
    if (t.at[a] < 0) continue;
    const double* ja = rows[a];
    for (Eigen::Index i = 0; i < t.width[a]; ++i) ne.g[t.at[a] + i] += ja[i] * residual;
    for (std::size_t b = a; b < t.at.size(); ++b) {  // the upper triangle: row block <= column block
      if (t.at[b] < 0) continue;
      const bool aFirst = t.at[a] <= t.at[b];
      const std::size_t lo = aFirst ? a : b, hi = aFirst ? b : a;
      const double *jlo = rows[lo], *jhi = rows[hi];
      for (Eigen::Index c = 0; c < t.width[hi]; ++c) {
        double* column = H + (t.at[hi] + c) * ld + t.at[lo];
        for (Eigen::Index r = 0; r < t.width[lo]; ++r) column[r] += jlo[r] * jhi[c];
      }
    }
  }
}

NormalEquations NormalEquationsBuilder::build() const {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  NormalEquations ne;
  ne.H = Eigen::MatrixXd::Zero(size_, size_);
  ne.g = Eigen::VectorXd::Zero(size_);
  // One scratch buffer for every residual block's Jacobians (no allocation per block).
  std::vector<double> scratch;
  std::vector<double*> pointers;
  std::vector<Eigen::Map<const RowMajor>> jacobians;
  for (const Term& t : terms_) {
    const std::size_t n = t.at.size();
    std::size_t need = t.residuals;
    for (std::size_t k = 0; k < n; ++k) need += static_cast<std::size_t>(t.residuals * t.width[k]);
    if (scratch.size() < need) scratch.resize(2 * need);
    double* next = scratch.data() + t.residuals;  // the residuals first
    pointers.assign(n, nullptr);
    jacobians.clear();
    for (std::size_t k = 0; k < n; ++k) {
      jacobians.emplace_back(next, t.residuals, t.width[k]);
      if (t.at[k] >= 0) pointers[k] = next;
      next += t.residuals * t.width[k];
    }
    double cost = 0.0;
    if (!problem_.EvaluateResidualBlock(t.id, true, &cost, scratch.data(), pointers.data()))
      throw Error("normal equations: a residual block could not be evaluated at the current values");
    ne.cost += cost;
    if (t.residuals == 1) {  // the DD factors (most blocks): rank-one updates by hand
      addRankOne(ne, t, pointers, scratch[0]);
      continue;
    }
    const Eigen::Map<const Eigen::VectorXd> residuals(scratch.data(), t.residuals);
    // The upper triangle only (mirrored at the end); lazyProduct: these are 1-15 rows, where
    // Eigen's general product costs more in set-up than in arithmetic.
    for (std::size_t a = 0; a < n; ++a) {
      if (t.at[a] < 0) continue;
      ne.g.segment(t.at[a], t.width[a]).noalias() += jacobians[a].transpose().lazyProduct(residuals);
      for (std::size_t b = a; b < n; ++b) {
        if (t.at[b] < 0) continue;
        const std::size_t lo = t.at[a] <= t.at[b] ? a : b, hi = lo == a ? b : a;
        ne.H.block(t.at[lo], t.at[hi], t.width[lo], t.width[hi]).noalias() +=
            jacobians[lo].transpose().lazyProduct(jacobians[hi]);
      }
    }
  }
  ne.H = ne.H.selfadjointView<Eigen::Upper>();
  return ne;
}

NormalEquations normalEquations(const ceres::Problem& problem, const BlockLayout& layout) {
  return NormalEquationsBuilder(problem, layout).build();
}

void applyStep(const ceres::Problem& problem, const BlockLayout& layout, const Eigen::VectorXd& step) {
  std::vector<double> moved;
  for (double* b : layout.blocks) {
    const Eigen::Index o = layout.offset.at(b);
    if (const ceres::Manifold* manifold = problem.GetManifold(b)) {
      moved.resize(manifold->AmbientSize());
      manifold->Plus(b, step.data() + o, moved.data());
      std::copy(moved.begin(), moved.end(), b);
    } else {
      const int n = problem.ParameterBlockSize(b);
      for (int i = 0; i < n; ++i) b[i] += step(o + i);
    }
  }
}

std::vector<double> valuesOf(const ceres::Problem& problem, const std::vector<double*>& blocks) {
  std::vector<double> values;
  for (double* b : blocks) values.insert(values.end(), b, b + problem.ParameterBlockSize(b));
  return values;
}

void restore(const ceres::Problem& problem, const std::vector<double*>& blocks, const std::vector<double>& values) {
  auto at = values.begin();
  for (double* b : blocks) {
    const int n = problem.ParameterBlockSize(b);
    std::copy(at, at + n, b);
    at += n;
  }
}

}  // namespace slipguard::graph
