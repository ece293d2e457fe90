#pragma once
// Helpers for the factor tests: evaluate a ceres::CostFunction at given parameter blocks, and
// compare every Jacobian block it returns against central numeric differences, or against
// another cost function's (an analytic one against its automatic-differentiation reference).
//
// Step: h_i = 1e-6 * max(|x_i|, 1) (relative). Positions are ~6.4e6 m, so h ~ 6 m; an absolute
// 1e-4 m step would drown in rounding: a 2e7 m range is only known to ~4e-9 m, which divided
// by 2e-4 m is a 2e-5 error in the derivative. With h ~ 6 m the truncation error of a range
// (third derivative ~ 1/r^2) is ~1e-14 relative and the rounding ~1e-9.
#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace slipguard::factors::test {

using Blocks = std::vector<std::vector<double>>;

inline std::vector<const double*> pointers(const Blocks& blocks) {
  std::vector<const double*> p;
  for (const auto& b : blocks) p.push_back(b.data());
  return p;
}

/// The residuals of `cost` at `blocks` (checks the block sizes against the cost function).
inline std::vector<double> evaluateResiduals(const ceres::CostFunction& cost, const Blocks& blocks) {
  const auto& sizes = cost.parameter_block_sizes();
  EXPECT_EQ(sizes.size(), blocks.size());
  for (std::size_t i = 0; i < std::min(sizes.size(), blocks.size()); ++i)
    EXPECT_EQ(static_cast<std::size_t>(sizes[i]), blocks[i].size()) << "block " << i;
  std::vector<double> residuals(cost.num_residuals());
  const auto p = pointers(blocks);
  EXPECT_TRUE(cost.Evaluate(p.data(), residuals.data(), nullptr));
  return residuals;
}

/// Every Jacobian block of `cost` at `blocks` against central differences:
/// |analytic - numeric| <= relTol * max(|numeric|, 1e-3 * largest |entry| of that block).
inline ::testing::AssertionResult jacobiansMatchNumeric(const ceres::CostFunction& cost, const Blocks& blocks,
                                                        double relTol = 1e-6, double relStep = 1e-6) {
  const int m = cost.num_residuals();
  const auto& sizes = cost.parameter_block_sizes();
  if (sizes.size() != blocks.size()) return ::testing::AssertionFailure() << "wrong number of parameter blocks";

  std::vector<std::vector<double>> jacobians(blocks.size());
  std::vector<double*> jacobianPointers;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    jacobians[b].assign(static_cast<std::size_t>(m) * blocks[b].size(), std::nan(""));
    jacobianPointers.push_back(jacobians[b].data());
  }
  std::vector<double> residuals(m);
  const auto p = pointers(blocks);
  if (!cost.Evaluate(p.data(), residuals.data(), jacobianPointers.data()))
    return ::testing::AssertionFailure() << "Evaluate failed";

  std::ostringstream failures;
  int failed = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::size_t n = blocks[b].size();
    std::vector<double> numeric(static_cast<std::size_t>(m) * n);
    for (std::size_t j = 0; j < n; ++j) {
      Blocks plus = blocks, minus = blocks;
      const double h = relStep * std::max(std::abs(blocks[b][j]), 1.0);
      plus[b][j] += h;
      minus[b][j] -= h;
      const std::vector<double> rp = evaluateResiduals(cost, plus);
      const std::vector<double> rm = evaluateResiduals(cost, minus);
      const double step = plus[b][j] - minus[b][j];  // the representable step
      for (int i = 0; i < m; ++i) numeric[i * n + j] = (rp[i] - rm[i]) / step;
    }
    double largest = 0.0;
    for (double v : numeric) largest = std::max(largest, std::abs(v));
    for (int i = 0; i < m; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const double a = jacobians[b][i * n + j], num = numeric[i * n + j];
        const double tolerance = relTol * std::max(std::abs(num), 1e-3 * largest);
        if (!(std::abs(a - num) <= tolerance)) {
          ++failed;
          failures << "\n  block " << b << " (" << i << "," << j << "): analytic " << a << " numeric " << num
                   << " difference " << (a - num) << " > " << tolerance;
        }
      }
  }
  if (failed) return ::testing::AssertionFailure() << failed << " Jacobian entries differ:" << failures.str();
  return ::testing::AssertionSuccess();
}

/// Two cost functions of the same blocks (an analytic one and its automatic-differentiation
/// reference) give the same residuals, within residualTol (absolute: the two sum ranges of 2e7 m
/// in different orders), and the same Jacobians, |a - b| <= relTol * max(|b|, 1e-12 * largest
/// |entry| of that block) (automatic differentiation is exact to rounding).
inline ::testing::AssertionResult sameResidualsAndJacobians(const ceres::CostFunction& a, const ceres::CostFunction& b,
                                                            const Blocks& blocks, double residualTol,
                                                            double relTol = 1e-10) {
  const int m = a.num_residuals();
  if (b.num_residuals() != m || a.parameter_block_sizes() != b.parameter_block_sizes())
    return ::testing::AssertionFailure() << "the cost functions have different shapes";
  auto evaluate = [&](const ceres::CostFunction& cost, std::vector<double>& residuals,
                      std::vector<std::vector<double>>& jacobians) {
    residuals.assign(m, std::nan(""));
    jacobians.assign(blocks.size(), {});
    std::vector<double*> pointersOut;
    for (std::size_t k = 0; k < blocks.size(); ++k) {
      jacobians[k].assign(static_cast<std::size_t>(m) * blocks[k].size(), std::nan(""));
      pointersOut.push_back(jacobians[k].data());
    }
    const auto p = pointers(blocks);
    return cost.Evaluate(p.data(), residuals.data(), pointersOut.data());
  };
  std::vector<double> ra, rb;
  std::vector<std::vector<double>> ja, jb;
  if (!evaluate(a, ra, ja) || !evaluate(b, rb, jb)) return ::testing::AssertionFailure() << "Evaluate failed";
  std::ostringstream failures;
  int failed = 0;
  for (int i = 0; i < m; ++i)
    if (!(std::abs(ra[i] - rb[i]) <= residualTol)) {
      ++failed;
      failures << "\n  residual " << i << ": " << ra[i] << " vs " << rb[i];
    }
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    double largest = 0.0;
    for (double v : jb[k]) largest = std::max(largest, std::abs(v));
    for (std::size_t e = 0; e < jb[k].size(); ++e)
      if (!(std::abs(ja[k][e] - jb[k][e]) <= relTol * std::max(std::abs(jb[k][e]), 1e-12 * largest))) {
        ++failed;
        failures << "\n  block " << k << " entry " << e << ": " << ja[k][e] << " vs " << jb[k][e];
      }
  }
  if (failed) return ::testing::AssertionFailure() << failed << " values differ:" << failures.str();
  return ::testing::AssertionSuccess();
}

}  // namespace slipguard::factors::test
