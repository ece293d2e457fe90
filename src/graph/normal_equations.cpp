#include "slipguard/graph/normal_equations.h"

#include "slipguard/core/error.h"

#include <ceres/manifold.h>


namespace slipguard::graph {

NormalEquationsBuilder::NormalEquationsBuilder(const ceres::Problem& problem, const BlockLayout& layout)
    : size_(layout.size), blocks_(problem, layout) {}

namespace {

using Term = ResidualBlocks::Term;

// H += j^T j and g += j^T r for a residual block of one row (j: its row, term by term).
void addRankOne(NormalEquations& ne, const Term* terms, std::size_t n, const double* const* rows, double residual) {
  double* H = ne.H.data();
  const Eigen::Index ld = ne.H.rows();
  for (std::size_t a = 0; a < n; ++a) {
    const double* ja = rows[a];
    for (int i = 0; i < terms[a].width; ++i) ne.g[terms[a].column + i] += ja[i] * residual;
    for (std::size_t b = a; b < n; ++b) {  // the upper triangle: row block <= column block
      const std::size_t lo = terms[a].column <= terms[b].column ? a : b, hi = lo == a ? b : a;
      const double *jlo = rows[lo], *jhi = rows[hi];
      for (int c = 0; c < terms[hi].width; ++c) {
        double* column = H + (terms[hi].column + c) * ld + terms[lo].column;
        for (int r = 0; r < terms[lo].width; ++r) column[r] += jlo[r] * jhi[c];
      }
    }
  }
}

}  // namespace

NormalEquations NormalEquationsBuilder::build() const {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  NormalEquations ne;
  ne.H = Eigen::MatrixXd::Zero(size_, size_);
  ne.g = Eigen::VectorXd::Zero(size_);
  ne.cost = blocks_.evaluate([&](const ResidualBlocks::Residual& r, const double* residual, const double* const* jacobians) {
    const Term* terms = blocks_.termsOf(r);
    const std::size_t n = r.termCount;
    if (r.rows == 1) {  // the DD factors (most blocks): rank-one updates by hand
      addRankOne(ne, terms, n, jacobians, residual[0]);
      return;
    }
    const Eigen::Map<const Eigen::VectorXd> residuals(residual, r.rows);
    // The upper triangle only (mirrored at the end); lazyProduct: these are 1-15 rows, where
    // Eigen's general product costs more in set-up than in arithmetic.
    for (std::size_t a = 0; a < n; ++a) {
      const Eigen::Map<const RowMajor> ja(jacobians[a], r.rows, terms[a].width);
      ne.g.segment(terms[a].column, terms[a].width).noalias() += ja.transpose().lazyProduct(residuals);
      for (std::size_t b = a; b < n; ++b) {
        const std::size_t lo = terms[a].column <= terms[b].column ? a : b, hi = lo == a ? b : a;
        const Eigen::Map<const RowMajor> jlo(jacobians[lo], r.rows, terms[lo].width), jhi(jacobians[hi], r.rows, terms[hi].width);
        ne.H.block(terms[lo].column, terms[hi].column, terms[lo].width, terms[hi].width).noalias() +=
            jlo.transpose().lazyProduct(jhi);
      }
    }
  });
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
