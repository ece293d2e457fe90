#include "slipguard/graph/ambiguity_fixing.h"

#include "slipguard/core/error.h"
#include "slipguard/core/statistics.h"
#include "slipguard/graph/sparse_covariance.h"
#include "slipguard/graph/time_blocks.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <map>
#include <set>
#include <numeric>

namespace slipguard::graph {
namespace {

// Union-find over arcs: two arcs in one carrier factor are in one component.
struct Components {
  std::vector<int> parent;
  explicit Components(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) { return parent[static_cast<std::size_t>(a)] == a ? a : parent[static_cast<std::size_t>(a)] = find(parent[static_cast<std::size_t>(a)]); }
  void join(int a, int b) { parent[static_cast<std::size_t>(find(a))] = find(b); }
};

bool overlap(const AmbiguityArc& a, const AmbiguityArc& b) {
  return a.firstEpoch <= b.lastEpoch && b.firstEpoch <= a.lastEpoch;
}

}  // namespace

std::vector<std::pair<int, int>> wideLanePairs(const std::vector<DdAmbiguity>& dds, const AmbiguityArcs& arcs,
                                               const std::map<char, std::vector<char>>& bands) {
  std::vector<std::pair<int, int>> pairs;
  std::vector<bool> used(dds.size(), false);
  for (std::size_t a = 0; a < dds.size(); ++a) {
    const AmbiguityArc& i1 = arcs[dds[a].arc];
    const AmbiguityArc& r1 = arcs[dds[a].refArc];
    const auto& sysBands = bands.at(i1.sat.systemChar());
    if (sysBands.size() < 2 || i1.band != sysBands[0]) continue;
    for (std::size_t b = 0; b < dds.size(); ++b) {
      if (used[b]) continue;
      const AmbiguityArc& i2 = arcs[dds[b].arc];
      const AmbiguityArc& r2 = arcs[dds[b].refArc];
      if (i2.band != sysBands[1] || i2.sat != i1.sat || r2.sat != r1.sat) continue;
      if (!overlap(i1, i2) || !overlap(r1, r2)) continue;
      pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
      used[b] = true;
      break;
    }
  }
  return pairs;
}


AmbiguityFixing resolveBatchAmbiguities(SessionProblem& problem, const gnss::AmbiguityResolutionOptions& options,
                                        std::size_t maxPerDecision, const FixModelTest& modelTest) {
  const double zLimit = twoSidedNormalQuantile(modelTest.falseAlarm);
  const auto start = std::chrono::steady_clock::now();
  AmbiguityFixing out;
  const AmbiguityArcs& arcs = problem.arcs();
  const std::size_t n = arcs.size();
  out.refOf.assign(n, -1);
  Components components(n);
  for (const auto& f : problem.factors())
    if (f.kind == FactorKind::Carrier) components.join(f.arc, f.refArc);
  // Reference of each component: its longest arc (that may be fixed). Float-only arcs (half-cycle
  // slips; every GLONASS arc, FDMA: no integer DD) link their component as any other but give no DD.
  std::map<int, int> longest;
  for (const auto& arc : arcs) {
    if (arc.floatOnly) continue;
    const int root = components.find(arc.id);
    const auto it = longest.find(root);
    if (it == longest.end() || arc.epochs > arcs[it->second].epochs) longest[root] = arc.id;
  }
  for (const auto& arc : arcs) {
    const auto it = longest.find(components.find(arc.id));
    out.refOf[static_cast<std::size_t>(arc.id)] = arc.floatOnly || it == longest.end() ? arc.id : it->second;
  }
  for (const auto& arc : arcs)
    if (out.refOf[static_cast<std::size_t>(arc.id)] != arc.id)
      out.dds.push_back(DdAmbiguity{arc.id, out.refOf[static_cast<std::size_t>(arc.id)], 0, 0, std::nullopt});
  if (out.dds.empty()) {
    out.reason = "no double-differenced ambiguity";
    return out;
  }

  // Blocks of DDs whose arcs start close in time, each decided with its joint marginal
  // covariance from the whole batch; in the time order a block's arcs and references all stay
  // past the last start among them, so that every pair of them is on the factor's pattern
  // (sparse_covariance.h).
  std::vector<int> startEpoch;
  for (const auto& dd : out.dds) startEpoch.push_back(arcs[dd.arc].firstEpoch);
  const auto blocks = timeBlocks(startEpoch, std::numeric_limits<int>::max(), maxPerDecision);
  std::map<int, int> keepUntil;
  for (const auto& block : blocks) {
    int lastStart = 0;
    for (const std::size_t k : block)
      lastStart = std::max({lastStart, arcs[out.dds[k].arc].firstEpoch, arcs[out.dds[k].refArc].firstEpoch});
    for (const std::size_t k : block)
      for (const int arc : {out.dds[k].arc, out.dds[k].refArc}) keepUntil[arc] = std::max(keepUntil[arc], lastStart);
  }
  const SparseCovariance covariance(problem.problem(), timeOrder(problem, keepUntil));
  if (!covariance.ok()) {
    out.reason = "the ambiguity covariance could not be computed (rank-deficient problem)";
    return out;
  }
  std::set<std::string> reasons;
  for (const auto& block : blocks) {
    std::vector<DdAmbiguity> dds;
    std::map<int, Eigen::Index> column;  // arc -> its place in the block's covariance
    std::vector<const double*> sdBlocks;
    auto place = [&](int arc) {
      if (column.emplace(arc, static_cast<Eigen::Index>(sdBlocks.size())).second) sdBlocks.push_back(problem.ambiguity(arc));
    };
    for (const std::size_t k : block) place(out.dds[k].refArc);
    for (const std::size_t k : block) place(out.dds[k].arc), dds.push_back(out.dds[k]);
    const Eigen::MatrixXd Qsd = covariance.matrix(sdBlocks);
    const Eigen::Index m = static_cast<Eigen::Index>(dds.size());
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(m, static_cast<Eigen::Index>(sdBlocks.size()));
    Eigen::VectorXd a(m);
    for (Eigen::Index k = 0; k < m; ++k) {
      DdAmbiguity& dd = dds[static_cast<std::size_t>(k)];
      D(k, column.at(dd.arc)) = 1.0;
      D(k, column.at(dd.refArc)) = -1.0;
      dd.floatValue = arcs[dd.arc].value - arcs[dd.refArc].value;
      a(k) = dd.floatValue;
    }
    const Eigen::MatrixXd Q = D * Qsd * D.transpose();
    for (Eigen::Index k = 0; k < m; ++k) dds[static_cast<std::size_t>(k)].sigma = std::sqrt(Q(k, k));
    // LAMBDA over the DDs of `keep` (indices into the block), its indices mapped back.
    auto resolve = [&](const std::vector<Eigen::Index>& keep) {
      const Eigen::Index n = static_cast<Eigen::Index>(keep.size());
      Eigen::VectorXd as(n);
      Eigen::MatrixXd Qs(n, n);
      std::vector<DdAmbiguity> ds;
      for (Eigen::Index x = 0; x < n; ++x) {
        as(x) = a(keep[static_cast<std::size_t>(x)]);
        ds.push_back(dds[static_cast<std::size_t>(keep[static_cast<std::size_t>(x)])]);
        for (Eigen::Index y = 0; y < n; ++y) Qs(x, y) = Q(keep[static_cast<std::size_t>(x)], keep[static_cast<std::size_t>(y)]);
      }
      gnss::WideLaneFirstResolution res;
      try {
        res = gnss::resolveWideLaneFirst(as, Qs, wideLanePairs(ds, arcs, problem.session().bands), options);
      } catch (const Error& e) {
        // A covariance LAMBDA refuses (not symmetric or not positive definite to its checks):
        // the block stays float, with the reason in summary.json.
        reasons.insert(std::string("integer resolution refused the DD covariance: ") + e.what());
        res = gnss::WideLaneFirstResolution{};
      }
      for (int& ix : res.final.fixedIndices) ix = static_cast<int>(keep[static_cast<std::size_t>(ix)]);
      return res;
    };
    std::vector<Eigen::Index> keep(static_cast<std::size_t>(m));
    std::iota(keep.begin(), keep.end(), Eigen::Index{0});
    gnss::WideLaneFirstResolution r = resolve(keep);
    out.wideLanesFixed += r.wideLanesFixed;
    if (!r.final.reason.empty()) reasons.insert(r.final.reason);
    // The float-vs-integer test (FixModelTest). The DDs that fail it leave the block and LAMBDA
    // decides the rest again, with its own ratio and success rate (the first decision's other
    // integers were chosen jointly with the failing ones), until a decision passes or none is left.
    for (int attempt = 0; r.final.fixed && attempt < 4; ++attempt) {
      std::set<Eigen::Index> failing;
      for (std::size_t j = 0; j < r.final.fixedIndices.size(); ++j) {
        const Eigen::Index ix = r.final.fixedIndices[j];
        const double scale = std::sqrt(Q(ix, ix) + modelTest.sigmaFloor * modelTest.sigmaFloor);
        if (std::abs(a(ix) - r.final.integers(static_cast<Eigen::Index>(j))) > zLimit * scale) failing.insert(ix);
      }
      if (failing.empty()) break;
      out.failingModelTest += static_cast<int>(failing.size());
      reasons.insert("fixed DDs whose floats lie more than " + std::to_string(zLimit).substr(0, 4) +
                     " sigmas from their integers left float, the rest decided again");
      keep.erase(std::remove_if(keep.begin(), keep.end(), [&](Eigen::Index ix) { return failing.count(ix) > 0; }), keep.end());
      r = keep.empty() || attempt == 3 ? gnss::WideLaneFirstResolution{} : resolve(keep);
    }
    if (r.final.fixed) {
      out.ratio = out.fixed ? std::min(out.ratio, r.final.ratio) : r.final.ratio;
      out.successRate = out.fixed ? out.successRate * r.final.successRate : r.final.successRate;
      out.fixed = true;
      // The fixed subset's fit to its integers, shared among its DDs (the hold check's allowance).
      const Eigen::Index nf = static_cast<Eigen::Index>(r.final.fixedIndices.size());
      Eigen::VectorXd e(nf);
      Eigen::MatrixXd Qf(nf, nf);
      for (Eigen::Index x = 0; x < nf; ++x) {
        e(x) = a(r.final.fixedIndices[static_cast<std::size_t>(x)]) - r.final.integers(x);
        for (Eigen::Index y = 0; y < nf; ++y)
          Qf(x, y) = Q(r.final.fixedIndices[static_cast<std::size_t>(x)], r.final.fixedIndices[static_cast<std::size_t>(y)]);
      }
      const double fitShare = e.dot(Qf.ldlt().solve(e)) / static_cast<double>(nf);
      for (std::size_t j = 0; j < r.final.fixedIndices.size(); ++j) {
        DdAmbiguity& dd = dds[static_cast<std::size_t>(r.final.fixedIndices[j])];
        dd.fixed = r.final.integers(static_cast<Eigen::Index>(j));
        dd.fit = fitShare;
        dd.ratio = r.final.ratio;
        out.fixedArcs.insert(dd.arc);
        out.fixedArcs.insert(dd.refArc);
      }
    }
    for (std::size_t i = 0; i < block.size(); ++i) {
      dds[i].block = out.decisionBlocks;
      out.dds[block[i]] = dds[i];
    }
    ++out.decisionBlocks;
  }
  for (const auto& reason : reasons) out.reason += (out.reason.empty() ? "" : "; ") + reason;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

void holdFixedAmbiguities(SessionProblem& problem, const AmbiguityFixing& fixing) {
  for (const auto& dd : fixing.dds)
    if (dd.fixed) problem.holdDoubleDifference(dd.arc, dd.refArc, *dd.fixed);
}

}  // namespace slipguard::graph
