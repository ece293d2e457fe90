#include "slipguard/graph/sparse_gauss_newton.h"

#include "slipguard/graph/normal_equations.h"
#include "slipguard/graph/sparse_normal_equations.h"

#include <Eigen/SparseCholesky>

namespace slipguard::graph {

GaussNewtonRun sparseGaussNewton(ceres::Problem& problem, const std::vector<double*>& order, double tolerance,
                                 int maxIterations) {
  GaussNewtonRun run;
  std::vector<double> before;
  double costBefore = 0.0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>> factor;
  SparseNormalEquationsBuilder normalEquations(problem, order);  // the same factors at every step
  const BlockLayout& layout = normalEquations.layout();
  for (int iteration = 0; iteration <= maxIterations; ++iteration) {
    const SparseNormalEquations& ne = normalEquations.evaluate();
    if (iteration == 0) run.initialCost = ne.cost;
    if (!before.empty() && !(ne.cost <= costBefore + tolerance)) {
      restore(problem, order, before);
      --run.iterations;
      run.handedOver = true;
      run.finalCost = costBefore;
      return run;
    }
    run.finalCost = ne.cost;
    if (iteration == maxIterations) break;
    if (iteration == 0) factor.analyzePattern(ne.H);  // the pattern stays: the same factors throughout
    factor.factorize(ne.H);
    const Eigen::VectorXd step = factor.info() == Eigen::Success ? Eigen::VectorXd(-factor.solve(ne.g)) : Eigen::VectorXd();
    if (step.size() == 0 || !step.allFinite() || (factor.vectorD().array() <= 0.0).any()) {
      run.handedOver = true;
      return run;
    }
    const double predicted = -0.5 * ne.g.dot(step);
    before = valuesOf(problem, order);
    costBefore = ne.cost;
    applyStep(problem, layout, step);
    ++run.iterations;
    if (predicted <= tolerance) {
      run.settled = true;
      run.finalCost = ne.cost - predicted;
      return run;
    }
  }
  return run;
}

}  // namespace slipguard::graph
