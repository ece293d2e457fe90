#include "factors/bias_random_walk_factor.h"

#include "factors/factor_checks.h"

#include <cmath>

namespace slipguard::factors {

BiasRandomWalkFactor::BiasRandomWalkFactor(double dt, const Eigen::Vector3d& gyroRandomWalk,
                                           const Eigen::Vector3d& accelRandomWalk) {
  constexpr const char* kName = "BiasRandomWalkFactor";
  detail::requirePositive(dt, kName, "dt");
  for (int k = 0; k < 3; ++k) {
    detail::requirePositive(gyroRandomWalk[k], kName, "gyro bias random walk");
    detail::requirePositive(accelRandomWalk[k], kName, "accel bias random walk");
    weights_[k] = 1.0 / (gyroRandomWalk[k] * std::sqrt(dt));
    weights_[k + 3] = 1.0 / (accelRandomWalk[k] * std::sqrt(dt));
  }
}

bool BiasRandomWalkFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  for (int k = 0; k < 6; ++k) residuals[k] = weights_[k] * (parameters[1][k] - parameters[0][k]);
  if (jacobians) {
    for (int b = 0; b < 2; ++b) {
      if (!jacobians[b]) continue;
      Eigen::Map<Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> J(jacobians[b]);
      J = (b == 0 ? -1.0 : 1.0) * weights_.asDiagonal().toDenseMatrix();
    }
  }
  return true;
}

}  // namespace slipguard::factors
