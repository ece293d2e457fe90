// Full, partial and wide-lane-first ambiguity resolution (see ambiguity_resolution.h).
#include "slipguard/gnss/ambiguity_resolution.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/lambda.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace slipguard::gnss {

namespace {

void checkInput(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q) {
  if (Q.rows() != Q.cols() || a.size() != Q.rows()) {
    std::ostringstream s;
    s << "ambiguity resolution: " << a.size() << " float ambiguities but a " << Q.rows() << " x " << Q.cols()
      << " covariance";
    throw Error(s.str());
  }
  if (!a.allFinite() || !Q.allFinite()) throw Error("ambiguity resolution: a NaN or infinite input");
  if (a.size() == 0) return;
  const double scale = Q.cwiseAbs().maxCoeff();
  if ((Q - Q.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw Error("ambiguity resolution: the covariance is not symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (Q + Q.transpose()));
  if (llt.info() != Eigen::Success) throw Error("ambiguity resolution: the covariance is not positive definite");
}

Eigen::VectorXd select(const Eigen::VectorXd& v, const std::vector<int>& idx) {
  Eigen::VectorXd out(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) out(i) = v(idx[i]);
  return out;
}

Eigen::MatrixXd select(const Eigen::MatrixXd& m, const std::vector<int>& rows, const std::vector<int>& cols) {
  Eigen::MatrixXd out(rows.size(), cols.size());
  for (size_t j = 0; j < cols.size(); ++j)
    for (size_t i = 0; i < rows.size(); ++i) out(i, j) = m(rows[i], cols[j]);
  return out;
}

/// Dropping order: largest variance first (ties: higher index first).
std::vector<int> dropOrder(const Eigen::MatrixXd& Q) {
  std::vector<int> order(Q.rows());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    return Q(i, i) != Q(j, j) ? Q(i, i) > Q(j, j) : i > j;
  });
  return order;
}

struct Attempt {
  bool valid = false;
  std::string failure;  // the LAMBDA error when the subset could not be searched
  double ratio = 0.0, successRate = 0.0;
  Eigen::VectorXd best;
};

Attempt tryFix(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q, const AmbiguityResolutionOptions& options) {
  Attempt out;
  LambdaSolution s;
  try {
    s = lambdaSolve(a, Q, 2);
  } catch (const Error& e) {  // search guard exceeded, or a subset numerically not PD
    out.failure = e.what();
    return out;
  }
  const double s1 = s.integers.squaredNorms[0], s2 = s.integers.squaredNorms[1];
  out.ratio = s1 > 0.0 ? s2 / s1 : std::numeric_limits<double>::infinity();
  out.successRate = s.successRate;
  out.best = s.integers.candidates[0];
  out.valid = out.ratio > options.ratioThreshold && out.successRate > options.minSuccessRate;
  return out;
}

std::string describe(const Attempt& last, int attempts, const AmbiguityResolutionOptions& options) {
  std::ostringstream s;
  s << "no subset of at least " << options.minFixed << " ambiguities validated after " << attempts
    << " attempt(s)";
  if (attempts > 0) {
    if (!last.failure.empty())
      s << "; last: " << last.failure;
    else
      s << "; last: ratio " << last.ratio << " (need > " << options.ratioThreshold << "), success rate "
        << last.successRate << " (need > " << options.minSuccessRate << ")";
  }
  return s.str();
}

// Partial fixing: drop the worst-determined ambiguities until the rest validates. One at a time
// for the first kLinearDrops (up to dozens of new arcs: every session of the test data), then
// with doubling steps and a bisection back to the smallest number dropped that validates: a
// session of 1000+ DDs with hundreds poorly determined would otherwise need hundreds of LAMBDA
// searches of 1000 (142 s of a 60-min solve). The bisection takes validation to be monotone in
// the number dropped, which it is not always: with 8 single drops, sept_3034 took a subset that
// validated with a wrong integer (11.8 cm off its L1-only solution); with 64 it keeps the
// one-at-a-time answer.
constexpr std::size_t kLinearDrops = 64;

AmbiguityResolution resolveChecked(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                                   const AmbiguityResolutionOptions& options) {
  AmbiguityResolution out;
  const int minFixed = std::max(1, options.minFixed);
  const std::vector<int> order = dropOrder(Q);  // order[0] is dropped first
  Attempt last;
  auto attempt = [&](std::size_t dropped, std::vector<int>& active) {
    active.assign(order.begin() + static_cast<std::ptrdiff_t>(dropped), order.end());
    std::sort(active.begin(), active.end());
    ++out.attempts;
    last = tryFix(select(a, active), select(Q, active, active), options);
    out.ratio = last.ratio;
    out.successRate = last.successRate;
    return last;
  };
  auto accept = [&](const std::vector<int>& active, const Attempt& at) {
    out.fixed = true;
    out.fixedIndices = active;
    out.integers = at.best;
    out.ratio = at.ratio;
    out.successRate = at.successRate;
    return out;
  };
  if (static_cast<int>(order.size()) >= minFixed) {
    const std::size_t maxDrop = order.size() - static_cast<std::size_t>(minFixed);
    std::vector<int> active;
    std::size_t lastFailed = 0;
    bool failed = false;
    for (std::size_t d = 0; d <= maxDrop;) {
      const Attempt at = attempt(d, active);
      if (at.valid) {
        if (!failed || d == lastFailed + 1) return accept(active, at);
        std::size_t lo = lastFailed, hi = d;  // lo fails, hi validates
        std::vector<int> bestActive = active;
        Attempt best = at;
        while (hi - lo > 1) {
          const std::size_t mid = lo + (hi - lo) / 2;
          const Attempt m = attempt(mid, active);
          if (m.valid) hi = mid, best = m, bestActive = active;
          else lo = mid;
        }
        return accept(bestActive, best);
      }
      lastFailed = d;
      failed = true;
      if (d == maxDrop) break;
      d = d < kLinearDrops ? d + 1 : std::min(2 * d, maxDrop);
    }
  }
  out.reason = describe(last, out.attempts, options);
  return out;
}

void checkPairs(const std::vector<std::pair<int, int>>& pairs, int n) {
  std::vector<bool> used(n, false);
  for (const auto& [i1, i2] : pairs)
    for (int i : {i1, i2}) {
      if (i < 0 || i >= n)
        throw Error("wide-lane resolution: pair index " + std::to_string(i) + " outside 0.." + std::to_string(n - 1));
      if (used[i]) throw Error("wide-lane resolution: ambiguity " + std::to_string(i) + " is in two pairs");
      used[i] = true;
    }
}

}  // namespace

AmbiguityResolution resolveAmbiguities(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                                       const AmbiguityResolutionOptions& options) {
  checkInput(a, Q);
  return resolveChecked(a, Q, options);
}

WideLaneFirstResolution resolveWideLaneFirst(const Eigen::VectorXd& a, const Eigen::MatrixXd& Q,
                                             const std::vector<std::pair<int, int>>& pairs,
                                             const AmbiguityResolutionOptions& options) {
  checkInput(a, Q);
  const int n = static_cast<int>(a.size());
  checkPairs(pairs, n);
  WideLaneFirstResolution out;
  const int m = static_cast<int>(pairs.size());
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(m, n);
  for (int p = 0; p < m; ++p) {
    W(p, pairs[p].first) = 1.0;
    W(p, pairs[p].second) = -1.0;
  }
  if (m > 0) {
    const Eigen::VectorXd w = W * a;
    const Eigen::MatrixXd Qww = W * Q * W.transpose();
    out.wideLane = resolveChecked(w, 0.5 * (Qww + Qww.transpose()), options);
  } else {
    out.wideLane.reason = "no wide-lane pairs";
  }
  if (!out.wideLane.fixed) {
    out.final = resolveChecked(a, Q, options);
    return out;
  }
  const std::vector<int>& fixedPairs = out.wideLane.fixedIndices;
  out.wideLanesFixed = static_cast<int>(fixedPairs.size());
  // Condition on the fixed wide lanes.
  const Eigen::MatrixXd WF = select(W, fixedPairs, [&] {
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    return all;
  }());
  const Eigen::VectorXd misclosure = WF * a - out.wideLane.integers;
  const Eigen::MatrixXd QaF = Q * WF.transpose();
  const Eigen::LLT<Eigen::MatrixXd> QFF(WF * QaF);
  const Eigen::VectorXd ac = a - QaF * QFF.solve(misclosure);
  const Eigen::MatrixXd Qc = Q - QaF * QFF.solve(QaF.transpose());
  // The i2 of a fixed wide lane follows from its i1: keep it out of the (singular) search.
  std::vector<int> dependentOf(n, -1);  // i2 -> position in fixedPairs
  for (size_t f = 0; f < fixedPairs.size(); ++f) dependentOf[pairs[fixedPairs[f]].second] = static_cast<int>(f);
  std::vector<int> free;
  for (int i = 0; i < n; ++i)
    if (dependentOf[i] < 0) free.push_back(i);
  // The decision is right only if the wide lanes are: its success rate is P_B(wide lanes) times
  // P_B of the conditional problem, and that product is what minSuccessRate validates (step 2
  // alone at minSuccessRate let sets through at P_B(wl) x P_B(c) ~ 0.5 x 0.5 for 0.5 asked).
  const double wideLaneRate = out.wideLane.successRate;
  AmbiguityResolutionOptions conditional = options;
  if (options.minSuccessRate > 0.0) conditional.minSuccessRate = options.minSuccessRate / wideLaneRate;
  const Eigen::MatrixXd Qfree = select(Qc, free, free);
  AmbiguityResolution reduced = resolveChecked(select(ac, free), 0.5 * (Qfree + Qfree.transpose()), conditional);
  reduced.successRate *= wideLaneRate;
  if (!reduced.fixed) {
    std::ostringstream s;
    s << reduced.reason << " (conditional on " << out.wideLanesFixed << " wide lane(s) of success rate "
      << wideLaneRate << ")";
    reduced.reason = s.str();
  }
  out.final = reduced;
  if (!reduced.fixed) return out;
  // Map back: fixed free ambiguities, plus N_i2 = N_i1 - w for each fixed wide lane whose i1 is fixed.
  std::vector<std::pair<int, double>> values;
  for (size_t k = 0; k < reduced.fixedIndices.size(); ++k)
    values.emplace_back(free[reduced.fixedIndices[k]], reduced.integers(k));
  std::vector<double> valueOf(n, std::numeric_limits<double>::quiet_NaN());
  for (const auto& [i, v] : values) valueOf[i] = v;
  for (size_t f = 0; f < fixedPairs.size(); ++f) {
    const auto& [i1, i2] = pairs[fixedPairs[f]];
    if (!std::isnan(valueOf[i1])) values.emplace_back(i2, valueOf[i1] - out.wideLane.integers(f));
  }
  std::sort(values.begin(), values.end());
  out.final.fixedIndices.clear();
  out.final.integers.resize(values.size());
  for (size_t k = 0; k < values.size(); ++k) {
    out.final.fixedIndices.push_back(values[k].first);
    out.final.integers(k) = values[k].second;
  }
  return out;
}

}  // namespace slipguard::gnss
