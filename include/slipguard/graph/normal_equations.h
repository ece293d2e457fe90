#pragma once
// The Gauss-Newton normal equations of a whole ceres::Problem at its current values, dense, in
// the parameter blocks' tangent spaces, with the robust losses applied as in a solve:
//
//   H = J^T J,   g = J^T r,   cost = sum over residual blocks of 1/2 rho(|r_i|^2).
//
// Built residual block by residual block (ceres::Problem::EvaluateResidualBlock): for the
// sliding window's ~230 parameters this is a fraction of a millisecond, where Problem::Evaluate
// (a new program and CRS structure per call) and a sparse J^T J took 2 ms, and a Ceres solve
// spent most of each epoch building its structures and running a supernodal factorisation
// through BLAS on what is a small, nearly dense system (graph/window_smoother.cpp).
#include "slipguard/graph/residual_blocks.h"

#include <Eigen/Core>

#include <ceres/problem.h>

#include <vector>

namespace slipguard::graph {

struct NormalEquations {
  Eigen::MatrixXd H;  // J^T J
  Eigen::VectorXd g;  // J^T r
  double cost = 0.0;  // 1/2 chi^2 after the losses
};

/// The residual blocks' structure (their blocks' columns), gathered once for repeated builds at
/// changing values (the iterations of one solve); valid while the problem's blocks stay the same.
/// Throws slipguard::Error when a residual block touches a non-constant block not in the layout;
/// a constant block gets no column.
class NormalEquationsBuilder {
 public:
  NormalEquationsBuilder(const ceres::Problem& problem, const BlockLayout& layout);
  /// Throws slipguard::Error when a cost function cannot be evaluated at the current values.
  NormalEquations build() const;

 private:
  Eigen::Index size_ = 0;
  ResidualBlocks blocks_;
};

/// One build (NormalEquationsBuilder(problem, layout).build()).
NormalEquations normalEquations(const ceres::Problem& problem, const BlockLayout& layout);

/// x <- x ⊞ step over the layout's blocks (their manifolds' Plus, or +).
void applyStep(const ceres::Problem& problem, const BlockLayout& layout, const Eigen::VectorXd& step);

/// The blocks' values one after another (restore() puts them back).
std::vector<double> valuesOf(const ceres::Problem& problem, const std::vector<double*>& blocks);
void restore(const ceres::Problem& problem, const std::vector<double*>& blocks, const std::vector<double>& values);

}  // namespace slipguard::graph
