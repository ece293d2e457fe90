#include "factors/attitude_random_walk_factor.h"

#include "factors/factor_checks.h"

#include <cmath>

namespace slipguard::factors {

AttitudeRandomWalkFactor::AttitudeRandomWalkFactor(double dt, double density) {
  constexpr const char* kName = "AttitudeRandomWalkFactor";
  detail::requirePositive(dt, kName, "dt");
  detail::requirePositive(density, kName, "density");
  weight_ = 1.0 / std::sqrt(density * dt);
}

ceres::CostFunction* AttitudeRandomWalkFactor::Create(double dt, double density) {
  return new ceres::AutoDiffCostFunction<AttitudeRandomWalkFactor, 3, 4, 4>(new AttitudeRandomWalkFactor(dt, density));
}

}  // namespace slipguard::factors
