// BiasRandomWalkFactor: residual (b_j - b_i) / (K sqrt(dt)) per component, Jacobians against
// numeric differences, bad input.
#include "factors/bias_random_walk_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace slipguard::factors {
namespace {

TEST(BiasRandomWalkFactor, ResidualIsTheChangeOverItsSigma) {
  const Eigen::Vector3d Kg(1e-5, 2e-5, 3e-5), Ka(1e-4, 2e-4, 4e-4);
  const BiasRandomWalkFactor f(4.0, Kg, Ka);  // sigma = K * 2
  const test::Blocks b = {{1e-3, 1e-3, 1e-3, 0.1, 0.1, 0.1}, {1.02e-3, 0.96e-3, 1.06e-3, 0.1004, 0.1, 0.0984}};
  const auto r = test::evaluateResiduals(f, b);
  const double expected[6] = {1.0, -1.0, 1.0, 2.0, 0.0, -2.0};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(r[k], expected[k], 1e-9) << k;
  EXPECT_TRUE(test::jacobiansMatchNumeric(f, b));
}

TEST(BiasRandomWalkFactor, RefusesNonPositiveIntervalsAndDensities) {
  const Eigen::Vector3d ok(1e-5, 1e-5, 1e-5);
  EXPECT_THROW(BiasRandomWalkFactor(0.0, ok, ok), Error);
  EXPECT_THROW(BiasRandomWalkFactor(1.0, Eigen::Vector3d(1e-5, 0.0, 1e-5), ok), Error);
  EXPECT_THROW(BiasRandomWalkFactor(1.0, ok, Eigen::Vector3d(1e-5, std::nan(""), 1e-5)), Error);
}

}  // namespace
}  // namespace slipguard::factors
