#include "factors/attitude_prior_factor.h"

#include "factors/factor_checks.h"

#include <cmath>

namespace slipguard::factors {

AttitudePriorFactor::AttitudePriorFactor(const Eigen::Quaterniond& mean, const Eigen::Vector3d& sigma)
    : sigma_(sigma) {
  constexpr const char* kName = "AttitudePriorFactor";
  for (int k = 0; k < 3; ++k) detail::requirePositive(sigma[k], kName, "sigma");
  if (!mean.coeffs().allFinite() || std::abs(mean.norm() - 1.0) > 1e-6)
    throw Error(std::string(kName) + ": the mean is not a unit quaternion");
  meanInverse_ = mean.conjugate();
}

ceres::CostFunction* AttitudePriorFactor::Create(const Eigen::Quaterniond& mean, const Eigen::Vector3d& sigma) {
  return new ceres::AutoDiffCostFunction<AttitudePriorFactor, 3, 4>(new AttitudePriorFactor(mean, sigma));
}

}  // namespace slipguard::factors
