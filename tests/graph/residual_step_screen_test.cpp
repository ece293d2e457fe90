// The residual step test on synthetic residual series: a step from one epoch on is found at its
// epoch with its size, a single outlier is not a step, a step the series cannot confirm (at its
// last epoch) waits, and the threshold follows the arc's own scatter.
#include "slipguard/graph/residual_step_screen.h"

#include <gtest/gtest.h>

#include <random>

namespace slipguard::graph {
namespace {

ArcResidualSeries noisySeries(int n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  ArcResidualSeries s;
  for (int k = 0; k < n; ++k) {
    s.epochs.push_back(100 + k);
    s.cycles.push_back(noise(rng));
    s.sigma.push_back(0.05);  // the model's (conservative) sigma
  }
  return s;
}

TEST(ResidualSteps, FindsAStepAtItsEpochWithItsSize) {
  ArcResidualSeries s = noisySeries(60, 0.01, 1);
  for (int k = 30; k < 60; ++k) s.cycles[static_cast<std::size_t>(k)] += 1.0;
  const auto steps = residualSteps(s, 7, ResidualStepOptions{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].arc, 7);
  EXPECT_EQ(steps[0].epoch, 130);
  EXPECT_NEAR(steps[0].jumpCycles, 1.0, 0.02);
  EXPECT_GT(steps[0].statistic, steps[0].threshold);
  EXPECT_EQ(steps[0].detector, "residual_step");
}

TEST(ResidualSteps, SmallStepsSeenAgainstTheArcsScatterNotTheModel) {
  // 0.2 cycles: 4 model sigmas per epoch, 20 of the series' own.
  ArcResidualSeries s = noisySeries(60, 0.01, 2);
  for (int k = 40; k < 60; ++k) s.cycles[static_cast<std::size_t>(k)] -= 0.2;
  const auto steps = residualSteps(s, 0, ResidualStepOptions{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].epoch, 140);
  EXPECT_NEAR(steps[0].jumpCycles, -0.2, 0.02);
  // Below minCycles: not a slip however clear.
  ResidualStepOptions strict;
  strict.minCycles = 0.3;
  EXPECT_TRUE(residualSteps(s, 0, strict).empty());
}

TEST(ResidualSteps, AnOutlierIsNotAStepNorIsNoise) {
  ArcResidualSeries s = noisySeries(200, 0.01, 3);
  s.cycles[50] += 3.0;      // one epoch
  s.cycles[120] -= 2.0;     // and another
  EXPECT_TRUE(residualSteps(s, 0, ResidualStepOptions{}).empty());
}

TEST(ResidualSteps, AStepMustPersist) {
  ArcResidualSeries s = noisySeries(40, 0.01, 4);
  s.cycles.back() += 1.0;  // the last epoch only: an outlier or a slip, nobody can tell yet
  EXPECT_TRUE(residualSteps(s, 0, ResidualStepOptions{}).empty());
  s.cycles[s.cycles.size() - 2] += 1.0;  // two epochs: minAfter
  const auto steps = residualSteps(s, 0, ResidualStepOptions{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].epoch, 100 + 38);
}

TEST(ResidualSteps, TwoStepsInOneArcAreTwoCandidates) {
  ArcResidualSeries s = noisySeries(80, 0.01, 5);
  for (int k = 20; k < 80; ++k) s.cycles[static_cast<std::size_t>(k)] += 2.0;
  for (int k = 55; k < 80; ++k) s.cycles[static_cast<std::size_t>(k)] -= 5.0;
  const auto steps = residualSteps(s, 0, ResidualStepOptions{});
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].epoch, 120);
  EXPECT_NEAR(steps[0].jumpCycles, 2.0, 0.02);
  EXPECT_EQ(steps[1].epoch, 155);
  EXPECT_NEAR(steps[1].jumpCycles, -5.0, 0.02);
}

// Short arcs (10 epochs or fewer) use the model's sigma: 0.17 cycles is then 4.3 sigmas of the
// step (threshold 4.9), not a slip, though 170 of the series' own.
TEST(ResidualSteps, ShortArcsUseTheModelSigma) {
  ArcResidualSeries s = noisySeries(10, 0.001, 6);
  for (int k = 5; k < 10; ++k) s.cycles[static_cast<std::size_t>(k)] += 0.17;
  EXPECT_TRUE(residualSteps(s, 0, ResidualStepOptions{}).empty());
  for (int k = 5; k < 10; ++k) s.cycles[static_cast<std::size_t>(k)] += 0.83;
  EXPECT_EQ(residualSteps(s, 0, ResidualStepOptions{}).size(), 1u);
}

}  // namespace
}  // namespace slipguard::graph
