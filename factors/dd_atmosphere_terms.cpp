#include "factors/dd_atmosphere_terms.h"

#include "factors/factor_checks.h"
#include "slipguard/core/constants.h"

namespace slipguard::factors {

DdAtmosphereTerms::DdAtmosphereTerms(ceres::CostFunction* inner, std::vector<double> coefficients, double sigma)
    : inner_(inner) {
  constexpr const char* kName = "DdAtmosphereTerms";
  if (!inner_ || inner_->num_residuals() != 1) throw Error(std::string(kName) + ": needs an inner cost function of one residual");
  detail::requirePositive(sigma, kName, "sigma");
  for (double c : coefficients) {
    detail::requireFinite(c, kName, "coefficient");
    gradient_.push_back(c / sigma);
  }
  innerBlocks_ = inner_->parameter_block_sizes().size();
  *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
  for (std::size_t j = 0; j < gradient_.size(); ++j) mutable_parameter_block_sizes()->push_back(1);
  set_num_residuals(1);
}

bool DdAtmosphereTerms::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (!inner_->Evaluate(parameters, residuals, jacobians)) return false;
  for (std::size_t j = 0; j < gradient_.size(); ++j) {
    residuals[0] += gradient_[j] * parameters[innerBlocks_ + j][0];
    if (jacobians && jacobians[innerBlocks_ + j]) jacobians[innerBlocks_ + j][0] = gradient_[j];
  }
  return true;
}

double ionosphereCoefficient(double frequencyHz, bool carrier) {
  const double ratio = constants::kFreqL1 / frequencyHz;
  return (carrier ? -1.0 : 1.0) * ratio * ratio;
}

}  // namespace slipguard::factors
