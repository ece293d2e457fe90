// ScalarRandomWalkFactor: (y_b - y_a) / (q sqrt(dt)), its Jacobians against numeric differences,
// bad input.
#include "factors/scalar_random_walk_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/error.h"

#include <gtest/gtest.h>

namespace slipguard::factors {
namespace {

TEST(ScalarRandomWalkFactor, WhitensTheStepByItsSigma) {
  const ScalarRandomWalkFactor f(4.0, 0.001);  // sigma = 0.001 * 2 = 2 mm
  EXPECT_NEAR(f.sigma(), 0.002, 1e-15);
  EXPECT_NEAR(test::evaluateResiduals(f, {{0.010}, {0.016}})[0], 3.0, 1e-12);
  EXPECT_NEAR(test::evaluateResiduals(f, {{0.016}, {0.010}})[0], -3.0, 1e-12);
  EXPECT_TRUE(test::jacobiansMatchNumeric(f, {{0.31}, {-0.2}}));
}

TEST(ScalarRandomWalkFactor, RejectsBadInput) {
  EXPECT_THROW(ScalarRandomWalkFactor(0.0, 0.001), Error);
  EXPECT_THROW(ScalarRandomWalkFactor(1.0, 0.0), Error);
  EXPECT_THROW(ScalarRandomWalkFactor(1.0, std::nan("")), Error);
}

}  // namespace
}  // namespace slipguard::factors
