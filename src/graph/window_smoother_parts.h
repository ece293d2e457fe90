#pragma once
// The pieces of graph::WindowSmoother its two source files share (window_smoother.cpp: states,
// solve, covariance, marginalisation; window_arcs.cpp: arcs, slips and integer fixing).
#include "slipguard/graph/normal_equations.h"
#include "slipguard/graph/window_smoother.h"

#include <Eigen/Cholesky>

#include <map>

namespace slipguard::graph {

// A state in the window with its epoch's observations and factors.
struct WindowSmoother::Slot {
  int index = 0;  // epoch counter since the start
  SessionEpoch epoch;
  NavState state;
  ArcOfCarrier arcOf;
  std::vector<FactorRecord> factors;  // the epoch's GNSS factors, the motion or IMU factors to the state before, priors
  Eigen::Matrix3d positionCovariance = Eigen::Matrix3d::Zero();
  bool hasCovariance = false;  // from the last linearisation that succeeded
};

// The window linearised at its solution: the Cholesky factor of H = J^T J over every parameter
// block, and the columns of H^-1 (the joint covariance) computed as they are asked for: an epoch
// needs those of the positions and, while something is to be fixed or repaired, of a few arcs,
// O(n^2) each instead of O(n^3) for the whole inverse.
struct WindowSmoother::Linearization {
  BlockLayout layout;  // every parameter block of the window and its tangent offset
  Eigen::LLT<Eigen::MatrixXd> factor;
  mutable std::map<Eigen::Index, Eigen::VectorXd> columns;
  const Eigen::VectorXd& column(Eigen::Index i) const {
    auto it = columns.find(i);
    if (it == columns.end()) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(factor.rows());
      e(i) = 1.0;
      it = columns.emplace(i, factor.solve(e)).first;
    }
    return it->second;
  }
  double covariance(const double* a, const double* b) const { return column(layout.offset.at(b))(layout.offset.at(a)); }
  double variance(const double* a) const { return covariance(a, a); }
};

}  // namespace slipguard::graph
