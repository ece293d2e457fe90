#include "factors/dd_doppler_factor.h"

#include "factors/factor_checks.h"

namespace slipguard::factors {

DoubleDifferencedDopplerFactor::DoubleDifferencedDopplerFactor(const DdSatellites& sats, double observedRangeRate,
                                                               double baseTerm, double sigma)
    : sats_(sats), observed_(observedRangeRate), baseTerm_(baseTerm), sigma_(sigma) {
  constexpr const char* kName = "DoubleDifferencedDopplerFactor";
  detail::requireSatellites(sats, kName);
  detail::requireFinite(observedRangeRate, kName, "observed DD range rate");
  detail::requireFinite(baseTerm, kName, "base term");
  detail::requirePositive(sigma, kName, "sigma");
}

double DoubleDifferencedDopplerFactor::evaluate(const double* p, const double* v, Eigen::Vector3d& dp,
                                                Eigen::Vector3d& dv) const {
  Eigen::Vector3d dpRef, dvRef;
  const double predicted = (sagnacRangeRate(sats_.sat, sats_.satVelocity, p, v, dp, dv) -
                            sagnacRangeRate(sats_.ref, sats_.refVelocity, p, v, dpRef, dvRef)) -
                           baseTerm_;
  dp = (dp - dpRef) / sigma_;
  dv = (dv - dvRef) / sigma_;
  return (predicted - observed_) / sigma_;
}

namespace {

class DopplerCost final : public ceres::SizedCostFunction<1, 3, 3> {
 public:
  explicit DopplerCost(const DoubleDifferencedDopplerFactor& factor) : factor_(factor) {}
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    Eigen::Vector3d dp, dv;
    residual[0] = factor_.evaluate(x[0], x[1], dp, dv);
    if (jacobians) {
      if (jacobians[0]) Eigen::Map<Eigen::Vector3d>{jacobians[0]} = dp;
      if (jacobians[1]) Eigen::Map<Eigen::Vector3d>{jacobians[1]} = dv;
    }
    return true;
  }

 private:
  DoubleDifferencedDopplerFactor factor_;
};

}  // namespace

ceres::CostFunction* DoubleDifferencedDopplerFactor::Create(const DdSatellites& sats, double observedRangeRate,
                                                            double baseTerm, double sigma) {
  return new DopplerCost(DoubleDifferencedDopplerFactor(sats, observedRangeRate, baseTerm, sigma));
}

}  // namespace slipguard::factors
