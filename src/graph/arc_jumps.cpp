#include "slipguard/graph/arc_jumps.h"

#include "slipguard/core/error.h"
#include "slipguard/core/statistics.h"
#include "slipguard/graph/sparse_covariance.h"
#include "slipguard/graph/time_blocks.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace slipguard::graph {

std::vector<std::vector<std::size_t>> jumpBlocks(const std::vector<ArcJump>& jumps, const AmbiguityArcs& arcs,
                                                 int maxGapEpochs, std::size_t maxJumps) {
  std::vector<int> breakEpoch;
  for (const auto& j : jumps) breakEpoch.push_back(arcs[j.after].firstEpoch);
  return timeBlocks(breakEpoch, maxGapEpochs, maxJumps);
}

std::optional<std::vector<Eigen::MatrixXd>> estimateArcJumps(SessionProblem& problem, std::vector<ArcJump>& jumps,
                                                             const std::vector<std::vector<std::size_t>>& blocks) {
  std::vector<Eigen::MatrixXd> out;
  if (jumps.empty()) return out;
  // A block's arcs all stay in the elimination order past its last break: every pair of them
  // is then on the factor's pattern (no solve), and the other arcs leave at their end.
  std::map<int, int> keepUntil;
  for (const auto& block : blocks) {
    int last = 0;
    for (const std::size_t k : block) last = std::max(last, problem.arcs()[jumps[k].after].firstEpoch);
    for (const std::size_t k : block)
      for (const int arc : {jumps[k].before, jumps[k].after}) keepUntil[arc] = std::max(keepUntil[arc], last);
  }
  const SparseCovariance covariance(problem.problem(), timeOrder(problem, keepUntil));
  for (const auto& block : blocks) {
    std::map<int, Eigen::Index> index;
    std::vector<const double*> arcBlocks;
    for (const std::size_t k : block)
      for (const int arc : {jumps[k].before, jumps[k].after})
        if (index.emplace(arc, static_cast<Eigen::Index>(arcBlocks.size())).second) arcBlocks.push_back(problem.ambiguity(arc));
    const Eigen::MatrixXd Q = covariance.matrix(arcBlocks);
    const Eigen::Index m = static_cast<Eigen::Index>(block.size());
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(m, static_cast<Eigen::Index>(arcBlocks.size()));
    for (Eigen::Index i = 0; i < m; ++i) {
      ArcJump& j = jumps[block[static_cast<std::size_t>(i)]];
      D(i, index.at(j.after)) = 1;
      D(i, index.at(j.before)) = -1;
      j.floatCycles = problem.arcs()[j.after].value - problem.arcs()[j.before].value;
    }
    out.push_back(D * Q * D.transpose());
    for (Eigen::Index i = 0; i < m; ++i) jumps[block[static_cast<std::size_t>(i)]].sigma = std::sqrt(std::max(0.0, out.back()(i, i)));
  }
  return out;
}

namespace {

// The rows that go to LAMBDA: a jump itself (pivot = -1), or, where every arc of a system and
// signal breaks at one epoch (a tunnel), a jump minus its cluster's pivot (the best-determined
// jump of that cluster): the cluster's common shift is the SD null space again, observable
// only through the ambiguity priors, but the differences are as good as the IMU bridge.
struct TestedRow {
  std::size_t jump;
  std::optional<std::size_t> pivot;
};

std::vector<TestedRow> testedRows(const std::vector<ArcJump>& jumps, const Eigen::MatrixXd& C, const AmbiguityArcs& arcs,
                                  double maxSigma, std::set<std::size_t>& pivots) {
  std::vector<TestedRow> rows;
  std::map<std::pair<std::string, int>, std::vector<std::size_t>> clusters;  // (group, epoch) -> jumps
  for (std::size_t k = 0; k < jumps.size(); ++k) {
    const AmbiguityArc& after = arcs[jumps[k].after];
    if (jumps[k].sigma <= maxSigma) rows.push_back({k, std::nullopt});
    else clusters[{after.group(), after.firstEpoch}].push_back(k);
  }
  for (const auto& [key, members] : clusters) {
    if (members.size() < 2) continue;
    const std::size_t pivot = *std::min_element(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      return jumps[a].sigma < jumps[b].sigma;
    });
    bool any = false;
    for (const std::size_t k : members) {
      const Eigen::Index i = static_cast<Eigen::Index>(k), p = static_cast<Eigen::Index>(pivot);
      if (k == pivot || C(i, i) + C(p, p) - 2 * C(i, p) > maxSigma * maxSigma) continue;
      rows.push_back({k, pivot});
      any = true;
    }
    if (any) pivots.insert(pivot);
  }
  return rows;
}

}  // namespace

ArcJumpValidation resolveArcJumps(std::vector<ArcJump>& jumps, const Eigen::MatrixXd& covariance, const AmbiguityArcs& arcs,
                                  const std::map<char, std::vector<char>>& bands,
                                  const gnss::AmbiguityResolutionOptions& options, double maxSigma,
                                  double modelFalseAlarm, double jumpSigmaFloor) {
  ArcJumpValidation out;
  std::set<std::size_t> pivots;
  const std::vector<TestedRow> rows = testedRows(jumps, covariance, arcs, maxSigma, pivots);
  out.tested = static_cast<int>(rows.size());
  if (rows.empty()) {
    out.reason = "no jump determined to " + std::to_string(maxSigma) + " cycles";
    return out;
  }
  const Eigen::Index m = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, static_cast<Eigen::Index>(jumps.size()));
  Eigen::VectorXd J(static_cast<Eigen::Index>(jumps.size()));
  for (std::size_t k = 0; k < jumps.size(); ++k) J(static_cast<Eigen::Index>(k)) = jumps[k].floatCycles;
  for (Eigen::Index i = 0; i < m; ++i) {
    T(i, static_cast<Eigen::Index>(rows[static_cast<std::size_t>(i)].jump)) = 1;
    if (const auto p = rows[static_cast<std::size_t>(i)].pivot) T(i, static_cast<Eigen::Index>(*p)) = -1;
  }
  const Eigen::VectorXd a = T * J;
  const Eigen::MatrixXd Q = T * covariance * T.transpose();
  // Wide-lane pairs: one satellite's first two bands breaking at the same epoch.
  std::vector<std::pair<int, int>> pairs;
  for (Eigen::Index i = 0; i < m; ++i) {
    const AmbiguityArc& x = arcs[jumps[rows[static_cast<std::size_t>(i)].jump].after];
    const auto& sysBands = bands.at(x.sat.systemChar());
    if (sysBands.size() < 2 || x.band != sysBands[0]) continue;
    for (Eigen::Index j = 0; j < m; ++j) {
      const AmbiguityArc& y = arcs[jumps[rows[static_cast<std::size_t>(j)].jump].after];
      if (y.sat == x.sat && y.band == sysBands[1] && y.firstEpoch == x.firstEpoch) {
        pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
        break;
      }
    }
  }
  gnss::WideLaneFirstResolution r;
  try {
    r = gnss::resolveWideLaneFirst(a, Q, pairs, options);
  } catch (const Error& e) {
    out.reason = std::string("the jumps' covariance was refused: ") + e.what();
    return out;
  }
  out.ratio = r.final.ratio;
  out.successRate = r.final.successRate;
  out.reason = r.final.reason;
  if (!r.final.fixed) return out;
  // The model test per epoch of the fixed rows.
  std::map<int, std::vector<std::size_t>> byEpoch;  // epoch -> positions in fixedIndices
  for (std::size_t i = 0; i < r.final.fixedIndices.size(); ++i)
    byEpoch[arcs[jumps[rows[static_cast<std::size_t>(r.final.fixedIndices[i])].jump].after].firstEpoch].push_back(i);
  std::vector<bool> fits(r.final.fixedIndices.size(), true);
  for (const auto& [epoch, members] : byEpoch) {
    const Eigen::Index n = static_cast<Eigen::Index>(members.size());
    Eigen::VectorXd e(n);
    Eigen::MatrixXd Qe(n, n);
    for (Eigen::Index x = 0; x < n; ++x) {
      const Eigen::Index ix = r.final.fixedIndices[members[static_cast<std::size_t>(x)]];
      e(x) = a(ix) - r.final.integers(static_cast<Eigen::Index>(members[static_cast<std::size_t>(x)]));
      for (Eigen::Index y = 0; y < n; ++y) Qe(x, y) = Q(ix, r.final.fixedIndices[members[static_cast<std::size_t>(y)]]);
    }
    // The fit with the batch's own covariance predicts the merge's cost rise; the test allows
    // for the multipath floor on top.
    const double fit = e.dot(Qe.ldlt().solve(e));
    Qe.diagonal().array() += jumpSigmaFloor * jumpSigmaFloor;
    const double F = e.dot(Qe.ldlt().solve(e));
    if (F <= chiSquareUpperQuantile(static_cast<int>(n), modelFalseAlarm)) {
      out.fitOfValidated += fit;
      for (const std::size_t i : members)
        jumps[rows[static_cast<std::size_t>(r.final.fixedIndices[i])].jump].fit = fit / static_cast<double>(n);
      continue;
    }
    for (const std::size_t i : members) fits[i] = false;
    ++out.epochsFailingModelTest;
  }
  // A cluster's common shift is arbitrary for every DD: the pivot takes its float jump rounded
  // (the priors' phase-minus-code estimate), the others their validated difference on top.
  std::set<std::size_t> usedPivots;
  for (std::size_t i = 0; i < r.final.fixedIndices.size(); ++i) {
    if (!fits[i]) continue;
    const TestedRow& row = rows[static_cast<std::size_t>(r.final.fixedIndices[i])];
    long long integer = std::llround(r.final.integers(static_cast<Eigen::Index>(i)));
    if (row.pivot) {
      integer += std::llround(jumps[*row.pivot].floatCycles);
      usedPivots.insert(*row.pivot);
    }
    jumps[row.jump].integer = integer;
    ++out.validated;
  }
  for (const std::size_t p : usedPivots) {
    jumps[p].integer = std::llround(jumps[p].floatCycles);
    jumps[p].commonShift = true;
    ++out.validated;
    ++out.tested;  // counted with the rows it anchors
  }
  return out;
}

ArcJumpValidation resolveArcJumpBlocks(std::vector<ArcJump>& jumps, const std::vector<std::vector<std::size_t>>& blocks,
                                       const std::vector<Eigen::MatrixXd>& covariances, const AmbiguityArcs& arcs,
                                       const std::map<char, std::vector<char>>& bands,
                                       const gnss::AmbiguityResolutionOptions& options, double maxSigma,
                                       double modelFalseAlarm, double jumpSigmaFloor) {
  if (blocks.size() != covariances.size()) throw Error("arc jumps: one covariance per block expected");
  ArcJumpValidation out;
  bool anyFixed = false;
  std::set<std::string> reasons;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    std::vector<ArcJump> sub;
    for (const std::size_t k : blocks[b]) sub.push_back(jumps[k]);
    const ArcJumpValidation v = resolveArcJumps(sub, covariances[b], arcs, bands, options, maxSigma, modelFalseAlarm, jumpSigmaFloor);
    for (std::size_t i = 0; i < sub.size(); ++i) jumps[blocks[b][i]] = sub[i];
    out.tested += v.tested;
    out.validated += v.validated;
    out.epochsFailingModelTest += v.epochsFailingModelTest;
    out.fitOfValidated += v.fitOfValidated;
    if (v.validated > 0) {
      out.ratio = anyFixed ? std::min(out.ratio, v.ratio) : v.ratio;
      out.successRate = anyFixed ? out.successRate * v.successRate : v.successRate;
      anyFixed = true;
    } else if (!v.reason.empty()) {
      reasons.insert(v.reason);
    }
  }
  for (const auto& r : reasons) out.reason += (out.reason.empty() ? "" : "; ") + r;
  return out;
}

}  // namespace slipguard::graph
