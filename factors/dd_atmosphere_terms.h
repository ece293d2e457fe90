#pragma once
// Estimated atmosphere in a DD code or carrier factor: the factor's whitened residual plus
// linear terms in extra scalar parameter blocks,
//
//   r = r_inner(x) + sum_j (c_j / sigma) y_j,
//
// r_inner any DD code or carrier cost function (with or without the lever arm; its own blocks x
// come first), y_j the atmosphere states and c_j their coefficients in metres per unit:
//   single-differenced slant ionosphere I_s (m of group delay at f_L1 = 1575.42 MHz) of the
//     satellite and of the reference: code  +(f_L1/f_s)^2 I_s - (f_L1/f_r)^2 I_r,
//     carrier the opposite signs (the phase advances by what the group is delayed);
//   relative zenith wet delay T (rover - base, m): code and carrier +(m_w(el_s) - m_w(el_r)),
//     m_w the wet mapping function at the rover (gnss/niell_mapping.h).
// sigma is the inner factor's (the caller passes it; the residual stays in sigmas).
//
// Parameter blocks: those of the inner cost function, then one block of size 1 per term.
#include <ceres/cost_function.h>

#include <memory>
#include <vector>

namespace slipguard::factors {

class DdAtmosphereTerms final : public ceres::CostFunction {
 public:
  /// Takes ownership of `inner` (one residual). `coefficients` (m per unit) one per extra block,
  /// finite; sigma > 0 (m). Throws slipguard::Error on bad input.
  DdAtmosphereTerms(ceres::CostFunction* inner, std::vector<double> coefficients, double sigma);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  std::vector<double> gradient_;  // c_j / sigma
  std::size_t innerBlocks_;
};

/// The ionosphere coefficient of a signal of frequency f (Hz) on the L1 slant delay: (f_L1/f)^2,
/// positive on code, negative on carrier.
double ionosphereCoefficient(double frequencyHz, bool carrier);

}  // namespace slipguard::factors
