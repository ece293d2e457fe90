#pragma once
// A scalar state that walks randomly between two epochs (an atmosphere state: the slant
// ionosphere of one satellite, the relative zenith wet delay).
//
// Model:      y_b - y_a ~ N(0, q^2 dt), q the walk's density (units per sqrt(s)), dt > 0.
// Error:      e = y_b - y_a
// Whitening:  residual = e / (q sqrt(dt))
//
// Parameter blocks: y_a[1], y_b[1].
#include <ceres/sized_cost_function.h>

namespace slipguard::factors {

class ScalarRandomWalkFactor final : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  /// dt > 0 (s), density > 0. Throws slipguard::Error otherwise.
  ScalarRandomWalkFactor(double dt, double density);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  double sigma() const { return 1.0 / weight_; }

 private:
  double weight_;  // 1 / (q sqrt(dt))
};

}  // namespace slipguard::factors
