#include "slipguard/graph/residual_step_screen.h"

#include "slipguard/core/statistics.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace slipguard::graph {
namespace {

// First differences needed before the arc's own scatter replaces the model's sigma.
constexpr int kMinScatterSamples = 10;

// The arc's own per-epoch scatter: the MAD of first differences, as a sigma of one value.
double scatterSigma(const std::vector<double>& s) {
  if (s.size() < 3) return 0.0;
  std::vector<double> d;
  for (std::size_t i = 1; i < s.size(); ++i) d.push_back(s[i] - s[i - 1]);
  const double m = median(d);
  for (double& x : d) x = std::abs(x - m);
  return 1.4826 * median(d) / std::sqrt(2.0);
}

}  // namespace

std::vector<ArcResidualSeries> arcResidualSeries(const SessionProblem& problem) {
  struct Sum {
    double cycles = 0, variance = 0;
    int n = 0;
  };
  std::vector<std::map<int, Sum>> byEpoch(problem.arcs().size());
  for (const auto& f : problem.factors()) {
    if (f.kind != FactorKind::Carrier) continue;
    const double metres = problem.evaluate(f).residual;
    for (const auto& [arc, sign] : {std::pair{f.arc, -1.0}, std::pair{f.refArc, 1.0}}) {
      // In cycles of each arc's own wavelength (the two differ for GLONASS FDMA).
      const double lambda = problem.arcs()[arc].wavelength;
      Sum& s = byEpoch[static_cast<std::size_t>(arc)][f.epoch];
      s.cycles += sign * (metres / lambda);
      s.variance += (f.sigma / lambda) * (f.sigma / lambda);
      ++s.n;
    }
  }
  std::vector<ArcResidualSeries> out(byEpoch.size());
  for (std::size_t a = 0; a < byEpoch.size(); ++a)
    for (const auto& [epoch, s] : byEpoch[a]) {
      out[a].epochs.push_back(epoch);
      out[a].cycles.push_back(s.cycles / s.n);
      out[a].sigma.push_back(std::sqrt(s.variance) / s.n);
    }
  return out;
}

std::vector<SlipCandidate> residualSteps(const ArcResidualSeries& series, int arc, const ResidualStepOptions& options) {
  const auto& s = series.cycles;
  const int n = static_cast<int>(s.size());
  std::vector<SlipCandidate> out;
  if (n < options.minAfter + 1) return out;
  const double z = twoSidedNormalQuantile(options.falseAlarm);
  const double scatter = scatterSigma(s);
  // The passing epochs of the current run and the best of them.
  SlipCandidate best;
  double bestDifference = -1;
  auto closeRun = [&]() {
    if (bestDifference >= 0) out.push_back(best);
    bestDifference = -1;
  };
  for (int e = 1; e < n; ++e) {
    const int b0 = std::max(0, e - options.window), a1 = std::min(n, e + options.window);
    const int nb = e - b0, na = a1 - e;
    if (na < options.minAfter) {
      closeRun();
      continue;
    }
    double modelVariance = 0;
    for (int i = b0; i < a1; ++i) modelVariance += series.sigma[static_cast<std::size_t>(i)] * series.sigma[static_cast<std::size_t>(i)];
    const double sigmaS = n > kMinScatterSamples ? scatter : std::sqrt(modelVariance / (a1 - b0));
    const double before = median({s.begin() + b0, s.begin() + e});
    const double jump = median({s.begin() + a1 - na, s.begin() + a1}) - before;
    const double sigmaJump = 1.2533 * sigmaS * std::sqrt(1.0 / nb + 1.0 / na);
    const double statistic = std::abs(jump) / sigmaJump;
    // The step must be there at e itself (not only in a window that an outlier at its end tips).
    const bool atEpoch = std::abs(s[static_cast<std::size_t>(e)] - before - jump) <= 0.5 * std::abs(jump);
    if (statistic <= z || std::abs(jump) < options.minCycles || !atEpoch) {
      closeRun();
      continue;
    }
    const double difference = std::abs(s[static_cast<std::size_t>(e)] - s[static_cast<std::size_t>(e - 1)]);
    if (difference > bestDifference) {
      bestDifference = difference;
      best.arc = arc;
      best.epoch = series.epochs[static_cast<std::size_t>(e)];
      best.detector = "residual_step";
      best.statistic = statistic;
      best.threshold = z;
      best.jumpCycles = jump;
    }
  }
  closeRun();
  return out;
}

std::vector<SlipCandidate> screenResidualSteps(const SessionProblem& problem, const ResidualStepOptions& options) {
  const auto series = arcResidualSeries(problem);
  std::vector<SlipCandidate> out;
  for (std::size_t a = 0; a < series.size(); ++a) {
    auto steps = residualSteps(series[a], static_cast<int>(a), options);
    out.insert(out.end(), steps.begin(), steps.end());
  }
  std::sort(out.begin(), out.end(), [](const SlipCandidate& x, const SlipCandidate& y) { return x.statistic > y.statistic; });
  return out;
}

}  // namespace slipguard::graph
