#include "factors/dd_pseudorange_factor.h"

#include "factors/factor_checks.h"

namespace slipguard::factors {

DoubleDifferencedPseudorangeFactor::DoubleDifferencedPseudorangeFactor(const DdSatellites& sats,
                                                                       double observedMetres,
                                                                       double baseTerm, double sigma)
    : sats_(sats), observed_(observedMetres), baseTerm_(baseTerm), sigma_(sigma) {
  constexpr const char* kName = "DoubleDifferencedPseudorangeFactor";
  detail::requireSatellites(sats, kName);
  detail::requireFinite(observedMetres, kName, "observed DD pseudorange");
  detail::requireFinite(baseTerm, kName, "base term");
  detail::requirePositive(sigma, kName, "sigma");
}

double DoubleDifferencedPseudorangeFactor::evaluate(const double* p, Eigen::Vector3d& dp) const {
  Eigen::Vector3d dRef;
  const double predicted = (sagnacRange(sats_.sat, p, dp) - sagnacRange(sats_.ref, p, dRef)) - baseTerm_;
  dp = (dp - dRef) / sigma_;
  return (predicted - observed_) / sigma_;
}

namespace {

class PseudorangeCost final : public ceres::SizedCostFunction<1, 3> {
 public:
  explicit PseudorangeCost(const DoubleDifferencedPseudorangeFactor& factor) : factor_(factor) {}
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    Eigen::Vector3d dp;
    residual[0] = factor_.evaluate(x[0], dp);
    if (jacobians && jacobians[0]) Eigen::Map<Eigen::Vector3d>{jacobians[0]} = dp;
    return true;
  }

 private:
  DoubleDifferencedPseudorangeFactor factor_;
};

}  // namespace

ceres::CostFunction* DoubleDifferencedPseudorangeFactor::Create(const DdSatellites& sats, double observedMetres,
                                                                double baseTerm, double sigma) {
  return new PseudorangeCost(DoubleDifferencedPseudorangeFactor(sats, observedMetres, baseTerm, sigma));
}

}  // namespace slipguard::factors
