#include "factors/dd_carrier_factor.h"

#include "factors/factor_checks.h"

namespace slipguard::factors {

DoubleDifferencedCarrierFactor::DoubleDifferencedCarrierFactor(const DdSatellites& sats, double observedMetres,
                                                               double baseTerm, double wavelength, double sigma)
    : DoubleDifferencedCarrierFactor(sats, observedMetres, baseTerm, wavelength, wavelength, sigma) {}

DoubleDifferencedCarrierFactor::DoubleDifferencedCarrierFactor(const DdSatellites& sats, double observedMetres,
                                                               double baseTerm, double satWavelength,
                                                               double refWavelength, double sigma)
    : sats_(sats),
      observed_(observedMetres),
      baseTerm_(baseTerm),
      satWavelength_(satWavelength),
      refWavelength_(refWavelength),
      sigma_(sigma) {
  constexpr const char* kName = "DoubleDifferencedCarrierFactor";
  detail::requireSatellites(sats, kName);
  detail::requireFinite(observedMetres, kName, "observed DD carrier phase");
  detail::requireFinite(baseTerm, kName, "base term");
  detail::requirePositive(satWavelength, kName, "wavelength");
  detail::requirePositive(refWavelength, kName, "reference wavelength");
  detail::requirePositive(sigma, kName, "sigma");
}

double DoubleDifferencedCarrierFactor::evaluate(const double* p, double N_sat, double N_ref, Eigen::Vector3d& dp) const {
  Eigen::Vector3d dRef;
  const double geometry = (sagnacRange(sats_.sat, p, dp) - sagnacRange(sats_.ref, p, dRef)) - baseTerm_;
  dp = (dp - dRef) / sigma_;
  return (geometry + refWavelength_ * (N_sat - N_ref) + (satWavelength_ - refWavelength_) * N_sat - observed_) / sigma_;
}

namespace {

class CarrierCost final : public ceres::SizedCostFunction<1, 3, 1, 1> {
 public:
  explicit CarrierCost(const DoubleDifferencedCarrierFactor& factor) : factor_(factor) {}
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    Eigen::Vector3d dp;
    residual[0] = factor_.evaluate(x[0], x[1][0], x[2][0], dp);
    if (jacobians) {
      if (jacobians[0]) Eigen::Map<Eigen::Vector3d>{jacobians[0]} = dp;
      if (jacobians[1]) jacobians[1][0] = factor_.satAmbiguityGradient();
      if (jacobians[2]) jacobians[2][0] = factor_.refAmbiguityGradient();
    }
    return true;
  }

 private:
  DoubleDifferencedCarrierFactor factor_;
};

}  // namespace

ceres::CostFunction* DoubleDifferencedCarrierFactor::Create(const DdSatellites& sats, double observedMetres,
                                                            double baseTerm, double wavelength, double sigma) {
  return new CarrierCost(DoubleDifferencedCarrierFactor(sats, observedMetres, baseTerm, wavelength, sigma));
}

ceres::CostFunction* DoubleDifferencedCarrierFactor::Create(const DdSatellites& sats, double observedMetres,
                                                            double baseTerm, double satWavelength,
                                                            double refWavelength, double sigma) {
  return new CarrierCost(
      DoubleDifferencedCarrierFactor(sats, observedMetres, baseTerm, satWavelength, refWavelength, sigma));
}

}  // namespace slipguard::factors
