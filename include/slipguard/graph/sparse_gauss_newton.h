#pragma once
// Gauss-Newton on a problem's sparse normal equations in a given elimination order
// (sparse_normal_equations.h), factorised by sparse LDL^T: the batch's stages in
// time order, where the factor is a band (a state per epoch and the arcs alive then), instead
// of a Ceres iteration's program evaluation, supernodal factorisation and trust-region step.
// The robust losses enter as Ceres applies them (the corrected Jacobians of a residual block's
// evaluation: iteratively reweighted). It stops at a step whose predicted decrease 1/2 g^T H^-1 g
// is at most `tolerance` (the settled stop of settled_callback.h); a step that raises the cost by
// more than `tolerance`, or normal equations that are not positive definite, restore the values
// before it and hand the problem back (handedOver): far from the minimum (the first stage, from
// SPP states metres off, with the robust losses on) Levenberg-Marquardt's damping is needed.
#include <ceres/problem.h>

#include <vector>

namespace slipguard::graph {

struct GaussNewtonRun {
  bool settled = false;
  bool handedOver = false;  // the values are those before the step that failed
  int iterations = 0;       // steps taken and kept
  double initialCost = 0.0, finalCost = 0.0;  // finalCost: at the last linearisation kept
};

GaussNewtonRun sparseGaussNewton(ceres::Problem& problem, const std::vector<double*>& order, double tolerance,
                                 int maxIterations);

}  // namespace slipguard::graph
