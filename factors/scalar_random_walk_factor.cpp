#include "factors/scalar_random_walk_factor.h"

#include "factors/factor_checks.h"

#include <cmath>

namespace slipguard::factors {

ScalarRandomWalkFactor::ScalarRandomWalkFactor(double dt, double density) {
  constexpr const char* kName = "ScalarRandomWalkFactor";
  detail::requirePositive(dt, kName, "dt");
  detail::requirePositive(density, kName, "density");
  weight_ = 1.0 / (density * std::sqrt(dt));
}

bool ScalarRandomWalkFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  residuals[0] = weight_ * (parameters[1][0] - parameters[0][0]);
  if (jacobians) {
    if (jacobians[0]) jacobians[0][0] = -weight_;
    if (jacobians[1]) jacobians[1][0] = weight_;
  }
  return true;
}

}  // namespace slipguard::factors
