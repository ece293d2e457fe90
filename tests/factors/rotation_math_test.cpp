// The autodiff quaternion exp/log of factors/rotation_math.h: equal to core's quaternionExp /
// quaternionLog, log(exp(phi)) = phi, q and -q give the same log, and finite derivatives at the
// zero rotation (where a naive sqrt of |phi|^2 would give NaN), matching numeric differences.
#include "factors/rotation_math.h"

#include "jacobian_check.h"
#include "slipguard/core/rotations.h"

#include <ceres/autodiff_cost_function.h>
#include <gtest/gtest.h>

namespace slipguard::factors {
namespace {

// log(q0 * exp(phi)) as a cost function of phi, for the derivatives.
struct ExpThenLog {
  Eigen::Quaterniond q0;
  template <typename T>
  bool operator()(const T* phi, T* out) const {
    const Eigen::Matrix<T, 3, 1> v(phi[0], phi[1], phi[2]);
    const Eigen::Matrix<T, 3, 1> r = autodiffQuaternionLog<T>(q0.cast<T>() * autodiffQuaternionExp<T>(v));
    for (int k = 0; k < 3; ++k) out[k] = r[k];
    return true;
  }
};

TEST(RotationMath, MatchesCoreAndInvertsItself) {
  for (const Eigen::Vector3d& phi : {Eigen::Vector3d(0.3, -1.2, 0.7), Eigen::Vector3d(1e-9, 0, -2e-9),
                                    Eigen::Vector3d(0, 0, 3.0)}) {
    const Eigen::Quaterniond q = autodiffQuaternionExp<double>(phi);
    EXPECT_LT(quaternionLog(q.conjugate() * quaternionExp(phi)).norm(), 1e-12) << phi.transpose();
    EXPECT_LT((autodiffQuaternionLog<double>(q) - phi).norm(), 1e-12) << phi.transpose();
    const Eigen::Quaterniond minus(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LT((autodiffQuaternionLog<double>(minus) - phi).norm(), 1e-12) << phi.transpose();
  }
}

TEST(RotationMath, DerivativesAreFiniteAtZeroAndMatchNumericDifferences) {
  const Eigen::Quaterniond q0 = quaternionExp(Eigen::Vector3d(0.2, 0.4, -0.9));
  ceres::AutoDiffCostFunction<ExpThenLog, 3, 3> cost(new ExpThenLog{q0});
  ceres::AutoDiffCostFunction<ExpThenLog, 3, 3> identity(new ExpThenLog{Eigen::Quaterniond::Identity()});
  // At q0 = I, phi = 0: log(exp(phi)) = phi, so the Jacobian is the identity.
  double phi[3] = {0, 0, 0}, r[3], J[9];
  double* jacobians[1] = {J};
  const double* parameters[1] = {phi};
  ASSERT_TRUE(identity.Evaluate(parameters, r, jacobians));
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(J[i], i % 4 == 0 ? 1.0 : 0.0, 1e-12) << i;
  EXPECT_TRUE(test::jacobiansMatchNumeric(cost, {{0.0, 0.0, 0.0}}, 1e-6, 1e-5));
  EXPECT_TRUE(test::jacobiansMatchNumeric(cost, {{0.1, -0.3, 0.2}}, 1e-6, 1e-5));
}

}  // namespace
}  // namespace slipguard::factors
