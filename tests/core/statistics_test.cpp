#include "slipguard/core/error.h"
#include "slipguard/core/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

using slipguard::normalQuantile;
using slipguard::twoSidedNormalQuantile;

// Quantiles of N(0,1) from Wichura's algorithm AS 241 (Python's statistics.NormalDist.inv_cdf,
// an implementation independent of this one), which agree with Abramowitz & Stegun table 26.5
// (e.g. 1.959964, 2.575829, 3.090232) to its printed digits; from the far tail to the centre.
TEST(NormalQuantile, MatchesPublishedValues) {
  struct Case { double p, z; };
  const Case cases[] = {
      {1e-12, -7.034483825301131}, {1e-9, -5.997807015007686}, {1e-6, -4.753424308822899},
      {0.0005, -3.2905267314918945}, {0.001, -3.090232306167814}, {0.005, -2.575829303548901},
      {0.01, -2.326347874040841},  {0.02425, -1.9729610513118845}, {0.025, -1.959963984540054},
      {0.05, -1.644853626951472},  {0.1, -1.281551565544601},  {0.2, -0.8416212335729143},
      {0.3, -0.5244005127080407},  {0.5, 0.0},                  {0.8, 0.8416212335729143},
      {0.975, 1.959963984540054},  {0.999, 3.090232306167814},  {0.9995, 3.2905267314918945},
  };
  for (const Case& c : cases) EXPECT_NEAR(normalQuantile(c.p), c.z, 1e-12 * (1.0 + std::abs(c.z))) << "p = " << c.p;
}

TEST(NormalQuantile, TwoSidedAndSymmetric) {
  EXPECT_NEAR(twoSidedNormalQuantile(1e-3), 3.2905267314918945, 1e-12);  // the 0.1 % slip threshold
  EXPECT_NEAR(twoSidedNormalQuantile(0.05), 1.959963984540054, 1e-12);
  for (double p : {1e-8, 0.003, 0.3, 0.49})
    EXPECT_NEAR(normalQuantile(p), -normalQuantile(1.0 - p), 1e-9 * (1.0 + std::abs(normalQuantile(p))));
}

TEST(NormalQuantile, RejectsProbabilitiesOutsideTheOpenInterval) {
  for (double p : {0.0, 1.0, -0.1, 1.5, std::nan("")}) EXPECT_THROW(normalQuantile(p), slipguard::Error) << p;
  EXPECT_THROW(twoSidedNormalQuantile(0.0), slipguard::Error);
}

// Reference values: the chi-square table of Abramowitz & Stegun 26.8 (upper 0.1 % and 5 % points).
TEST(ChiSquareQuantile, AgreesWithTheTable) {
  struct Case {
    int dof;
    double alpha, x, relative;
  };
  const Case cases[] = {{1, 1e-3, 10.828, 1e-4}, {2, 1e-3, 13.816, 1e-4}, {5, 0.05, 11.070, 1e-4},
                        {10, 1e-3, 29.588, 1e-4}, {30, 1e-3, 59.703, 1e-4}, {100, 1e-3, 149.449, 1e-4}};
  for (const Case& c : cases)
    EXPECT_NEAR(slipguard::chiSquareUpperQuantile(c.dof, c.alpha), c.x, c.relative * c.x) << c.dof << " dof, alpha " << c.alpha;
  EXPECT_THROW(slipguard::chiSquareUpperQuantile(0, 0.01), slipguard::Error);
  EXPECT_THROW(slipguard::chiSquareUpperQuantile(3, 1.0), slipguard::Error);
  // Two degrees of freedom in closed form: -2 ln(alpha).
  for (double alpha : {0.5, 1e-2, 1e-6}) EXPECT_NEAR(slipguard::chiSquareUpperQuantile(2, alpha), -2.0 * std::log(alpha), 1e-9);
  // One: the square of the two-sided normal quantile.
  EXPECT_NEAR(slipguard::chiSquareUpperQuantile(1, 1e-4), std::pow(twoSidedNormalQuantile(1e-4), 2), 1e-8);
}
