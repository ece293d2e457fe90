#include "factors/antenna_lever_arm.h"

#include "slipguard/core/rotations.h"

#include <ceres/manifold.h>
#include <ceres/sized_cost_function.h>

namespace slipguard::factors {

namespace {

Eigen::Vector3d antennaPositionOf(const double* p, const double* q, const Eigen::Vector3d& lever) {
  Eigen::Vector3d a;
  antennaPosition(p, q, lever, a.data());
  return a;
}

}  // namespace

Eigen::Matrix<double, 3, 4> rotatedVectorJacobian(const double* q, const Eigen::Vector3d& l) {
  const Eigen::Vector3d u(q[0], q[1], q[2]);
  const double w = q[3];
  const Eigen::Vector3d t = u.cross(l);
  Eigen::Matrix<double, 3, 4> J;
  J.leftCols<3>() = -2.0 * w * skew(l) - 2.0 * skew(t) - 2.0 * skew(u) * skew(l);
  J.col(3) = 2.0 * t;
  return J;
}

Eigen::Matrix<double, 3, 6> antennaPositionTangentJacobian(const double* q, const Eigen::Vector3d& lever) {
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
  ceres::EigenQuaternionManifold().PlusJacobian(q, plus.data());
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>().setIdentity();
  J.rightCols<3>() = rotatedVectorJacobian(q, lever) * plus;
  return J;
}

double LeverArmPseudorangeFactor::evaluate(const double* p, const double* q, Eigen::Vector3d& dp,
                                           Eigen::Vector4d& dq) const {
  const Eigen::Vector3d a = antennaPositionOf(p, q, lever_);
  const double r = inner_.evaluate(a.data(), dp);
  dq = rotatedVectorJacobian(q, lever_).transpose() * dp;
  return r;
}

double LeverArmCarrierFactor::evaluate(const double* p, const double* q, double N_sat, double N_ref,
                                       Eigen::Vector3d& dp, Eigen::Vector4d& dq) const {
  const Eigen::Vector3d a = antennaPositionOf(p, q, lever_);
  const double r = inner_.evaluate(a.data(), N_sat, N_ref, dp);
  dq = rotatedVectorJacobian(q, lever_).transpose() * dp;
  return r;
}

double LeverArmDopplerFactor::evaluate(const double* p, const double* v, const double* q, Eigen::Vector3d& dp,
                                       Eigen::Vector3d& dv, Eigen::Vector4d& dq) const {
  Eigen::Vector3d a, va;
  antennaPosition(p, q, lever_, a.data());
  antennaVelocity(v, q, lever_, bodyRate_, va.data());
  const double r = inner_.evaluate(a.data(), va.data(), dp, dv);
  // v_ant = v + C (w x l) - w_ie x (C l): both rotated vectors depend on q.
  const Eigen::Vector3d w_ie(0.0, 0.0, constants::kEarthRotationRate);
  const Eigen::Matrix<double, 3, 4> armJacobian = rotatedVectorJacobian(q, lever_);
  const Eigen::Matrix<double, 3, 4> rateJacobian =
      rotatedVectorJacobian(q, bodyRate_.cross(lever_)) - skew(w_ie) * armJacobian;
  dq = armJacobian.transpose() * dp + rateJacobian.transpose() * dv;
  return r;
}

namespace {

class LeverArmPseudorangeCost final : public ceres::SizedCostFunction<1, 3, 4> {
 public:
  explicit LeverArmPseudorangeCost(const LeverArmPseudorangeFactor& factor) : factor_(factor) {}
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    Eigen::Vector3d dp;
    Eigen::Vector4d dq;
    residual[0] = factor_.evaluate(x[0], x[1], dp, dq);
    if (jacobians) {
      if (jacobians[0]) Eigen::Map<Eigen::Vector3d>{jacobians[0]} = dp;
      if (jacobians[1]) Eigen::Map<Eigen::Vector4d>{jacobians[1]} = dq;
    }
    return true;
  }

 private:
  LeverArmPseudorangeFactor factor_;
};

class LeverArmCarrierCost final : public ceres::SizedCostFunction<1, 3, 4, 1, 1> {
 public:
  explicit LeverArmCarrierCost(const LeverArmCarrierFactor& factor) : factor_(factor) {}
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    Eigen::Vector3d dp;
    Eigen::Vector4d dq;
    residual[0] = factor_.evaluate(x[0], x[1], x[2][0], x[3][0], dp, dq);
    if (jacobians) {
      if (jacobians[0]) Eigen::Map<Eigen::Vector3d>{jacobians[0]} = dp;
      if (jacobians[1]) Eigen::Map<Eigen::Vector4d>{jacobians[1]} = dq;
      if (jacobians[2]) jacobians[2][0] = factor_.satAmbiguityGradient();
      if (jacobians[3]) jacobians[3][0] = factor_.refAmbiguityGradient();
    }
    return true;
  }

 private:
  LeverArmCarrierFactor factor_;
};

class LeverArmDopplerCost final : public ceres::SizedCostFunction<1, 3, 3, 4> {
 public:
  explicit LeverArmDopplerCost(const LeverArmDopplerFactor& factor) : factor_(factor) {}
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    Eigen::Vector3d dp, dv;
    Eigen::Vector4d dq;
    residual[0] = factor_.evaluate(x[0], x[1], x[2], dp, dv, dq);
    if (jacobians) {
      if (jacobians[0]) Eigen::Map<Eigen::Vector3d>{jacobians[0]} = dp;
      if (jacobians[1]) Eigen::Map<Eigen::Vector3d>{jacobians[1]} = dv;
      if (jacobians[2]) Eigen::Map<Eigen::Vector4d>{jacobians[2]} = dq;
    }
    return true;
  }

 private:
  LeverArmDopplerFactor factor_;
};

}  // namespace

ceres::CostFunction* LeverArmPseudorangeFactor::Create(const DoubleDifferencedPseudorangeFactor& inner,
                                                       const Eigen::Vector3d& lever) {
  return new LeverArmPseudorangeCost(LeverArmPseudorangeFactor(inner, lever));
}

ceres::CostFunction* LeverArmCarrierFactor::Create(const DoubleDifferencedCarrierFactor& inner,
                                                   const Eigen::Vector3d& lever) {
  return new LeverArmCarrierCost(LeverArmCarrierFactor(inner, lever));
}

ceres::CostFunction* LeverArmDopplerFactor::Create(const DoubleDifferencedDopplerFactor& inner,
                                                   const Eigen::Vector3d& lever, const Eigen::Vector3d& bodyRate) {
  return new LeverArmDopplerCost(LeverArmDopplerFactor(inner, lever, bodyRate));
}

}  // namespace slipguard::factors
