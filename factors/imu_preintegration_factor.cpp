#include "factors/imu_preintegration_factor.h"

#include "slipguard/core/earth.h"
#include "slipguard/core/error.h"
#include "slipguard/core/rotations.h"

#include <Eigen/Cholesky>

namespace slipguard::factors {

ImuPreintegrationFactor::ImuPreintegrationFactor(std::shared_ptr<const ins::ImuPreintegration> preintegration,
                                                 const Eigen::Vector3d& gravity)
    : preintegration_(std::move(preintegration)), gravity_(gravity), earthRate_(earthRotationEcef()) {
  constexpr const char* kName = "ImuPreintegrationFactor";
  if (!preintegration_ || !(preintegration_->duration() > 0.0))
    throw Error(std::string(kName) + ": the preintegrated interval is empty");
  if (!gravity.allFinite()) throw Error(std::string(kName) + ": gravity is not finite");
  const Eigen::Matrix<double, 9, 9>& P = preintegration_->covariance();
  if (!P.allFinite()) throw Error(std::string(kName) + ": covariance is not finite");
  earthTurn_ = quaternionExp(earthRate_ * preintegration_->duration());
  // S^T S = P^-1 with S = L^-1 for P = L L^T (lower L): S is lower triangular, S P S^T = I.
  const Eigen::LLT<Eigen::Matrix<double, 9, 9>> llt(P);
  if (llt.info() != Eigen::Success) throw Error(std::string(kName) + ": covariance is not positive definite");
  sqrtInformation_ = llt.matrixL().solve(Eigen::Matrix<double, 9, 9>::Identity());
}

ceres::CostFunction* ImuPreintegrationFactor::Create(std::shared_ptr<const ins::ImuPreintegration> preintegration,
                                                     const Eigen::Vector3d& gravity) {
  return new ceres::AutoDiffCostFunction<ImuPreintegrationFactor, 9, 3, 4, 3, 6, 3, 4, 3>(
      new ImuPreintegrationFactor(std::move(preintegration), gravity));
}

}  // namespace slipguard::factors
