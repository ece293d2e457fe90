#include "slipguard/graph/sparse_normal_equations.h"

#include "slipguard/core/error.h"

#include <ceres/cost_function.h>

#include <algorithm>
#include <cstdint>

namespace slipguard::graph {

SparseNormalEquationsBuilder::SparseNormalEquationsBuilder(const ceres::Problem& problem,
                                                           const std::vector<double*>& order)
    : problem_(problem) {
  std::unordered_map<const double*, int> blockIndex;
  Eigen::Index size = 0;
  for (double* b : order) {
    if (!blockIndex.emplace(b, static_cast<int>(first_.size())).second)
      throw Error("sparse normal equations: a parameter block is listed twice");
    if (problem.IsParameterBlockConstant(b)) throw Error("sparse normal equations: a constant block is listed");
    const int width = problem.ParameterBlockTangentSize(b);
    out_.column[b] = {size, width};
    first_.push_back(size);
    width_.push_back(width);
    size += width;
  }

  // Each residual block's terms and the block pairs they couple (lower block first).
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  residuals_.reserve(ids.size());
  terms_.reserve(3 * ids.size());   // a DD carrier's position and two arcs, most factors fewer
  pairOf_.reserve(6 * ids.size());
  std::unordered_map<std::uint64_t, int> pairIndex;
  std::vector<std::pair<int, int>> blockPairs;
  std::vector<int> diagonalPair(first_.size(), -1);
  pairIndex.reserve(8 * first_.size());
  std::vector<double*> touched;
  std::size_t scratchSize = 0;
  for (const auto id : ids) {
    problem.GetParameterBlocksForResidualBlock(id, &touched);
    Residual r{id, problem.GetCostFunctionForResidualBlock(id)->num_residuals(), static_cast<int>(touched.size()),
               terms_.size(), 0, pairOf_.size()};
    std::size_t need = static_cast<std::size_t>(r.rows);
    for (std::size_t k = 0; k < touched.size(); ++k) {
      const auto it = blockIndex.find(touched[k]);
      if (it == blockIndex.end()) {  // constant blocks are not in the order, and get no column
        if (problem.IsParameterBlockConstant(touched[k])) continue;
        throw Error("sparse normal equations: a residual block touches a block not in the order");
      }
      terms_.push_back({static_cast<int>(k), it->second});
      need += static_cast<std::size_t>(r.rows * width_[static_cast<std::size_t>(it->second)]);
    }
    r.termCount = terms_.size() - r.firstTerm;
    scratchSize = std::max(scratchSize, need);
    for (std::size_t a = r.firstTerm; a < terms_.size(); ++a)
      for (std::size_t b = r.firstTerm; b < terms_.size(); ++b) {
        const int lo = terms_[a].block, hi = terms_[b].block;
        if (lo > hi || (lo == hi && a != b)) continue;  // each pair once, in the upper triangle
        if (lo == hi) {  // half of all pairs: no hash look-up for them
          int& diagonal = diagonalPair[static_cast<std::size_t>(lo)];
          if (diagonal < 0) diagonal = static_cast<int>(blockPairs.size()), blockPairs.emplace_back(lo, hi);
          pairOf_.push_back(diagonal);
          continue;
        }
        const std::uint64_t key = (static_cast<std::uint64_t>(lo) << 32) | static_cast<std::uint32_t>(hi);
        const auto [it, inserted] = pairIndex.emplace(key, static_cast<int>(blockPairs.size()));
        if (inserted) blockPairs.emplace_back(lo, hi);
        pairOf_.push_back(it->second);
      }
    residuals_.push_back(r);
  }
  scratch_.resize(scratchSize);

  // H's pattern, column by column: for each block, the earlier blocks it is coupled with (and
  // itself), their rows in order; where each pair's rows start in each of its columns.
  std::vector<std::vector<int>> pairsInColumnBlock(first_.size());
  for (int p = 0; p < static_cast<int>(blockPairs.size()); ++p)
    pairsInColumnBlock[static_cast<std::size_t>(blockPairs[static_cast<std::size_t>(p)].second)].push_back(p);
  startsOf_.resize(blockPairs.size());
  std::size_t startCount = 0;
  for (std::size_t p = 0; p < blockPairs.size(); ++p) {
    startsOf_[p] = startCount;
    startCount += static_cast<std::size_t>(width_[static_cast<std::size_t>(blockPairs[p].second)]);
  }
  starts_.resize(startCount);
  std::vector<int> outer(static_cast<std::size_t>(size) + 1, 0), inner;
  for (std::size_t hi = 0; hi < first_.size(); ++hi) {
    auto& pairs = pairsInColumnBlock[hi];
    std::sort(pairs.begin(), pairs.end(), [&](int x, int y) {
      return blockPairs[static_cast<std::size_t>(x)].first < blockPairs[static_cast<std::size_t>(y)].first;
    });
    for (int c = 0; c < width_[hi]; ++c) {
      for (const int p : pairs) {
        const std::size_t lo = static_cast<std::size_t>(blockPairs[static_cast<std::size_t>(p)].first);
        starts_[startsOf_[static_cast<std::size_t>(p)] + static_cast<std::size_t>(c)] = static_cast<int>(inner.size());
        const int rows = lo == hi ? c + 1 : width_[lo];
        for (int r = 0; r < rows; ++r) inner.push_back(static_cast<int>(first_[lo]) + r);
      }
      outer[static_cast<std::size_t>(first_[hi] + c) + 1] = static_cast<int>(inner.size());
    }
  }
  out_.H.resize(size, size);
  out_.H.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), out_.H.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), out_.H.innerIndexPtr());
  out_.g = Eigen::VectorXd::Zero(size);
}

const SparseNormalEquations& SparseNormalEquationsBuilder::evaluate() {
  double* H = out_.H.valuePtr();
  std::fill(H, H + out_.H.nonZeros(), 0.0);
  out_.g.setZero();
  out_.cost = 0.0;
  for (const Residual& r : residuals_) {
    jacobians_.assign(static_cast<std::size_t>(r.parameterCount), nullptr);
    double* next = scratch_.data() + r.rows;
    for (std::size_t t = r.firstTerm; t < r.firstTerm + r.termCount; ++t) {
      jacobians_[static_cast<std::size_t>(terms_[t].slot)] = next;
      next += r.rows * width_[static_cast<std::size_t>(terms_[t].block)];
    }
    double cost = 0.0;
    if (!problem_.EvaluateResidualBlock(r.id, true, &cost, scratch_.data(), jacobians_.data()))
      throw Error("sparse normal equations: a residual block could not be evaluated at the current values");
    out_.cost += cost;
    const double* residual = scratch_.data();
    std::size_t pair = r.firstPair;
    for (std::size_t a = r.firstTerm; a < r.firstTerm + r.termCount; ++a) {
      const std::size_t blockA = static_cast<std::size_t>(terms_[a].block);
      const int wa = width_[blockA];
      const double* ja = jacobians_[static_cast<std::size_t>(terms_[a].slot)];  // rows x wa, row-major
      for (int c = 0; c < wa; ++c) {
        double s = 0.0;
        for (int k = 0; k < r.rows; ++k) s += ja[k * wa + c] * residual[k];
        out_.g(first_[blockA] + c) += s;
      }
      for (std::size_t b = r.firstTerm; b < r.firstTerm + r.termCount; ++b) {
        const std::size_t blockB = static_cast<std::size_t>(terms_[b].block);
        if (blockA > blockB || (blockA == blockB && a != b)) continue;  // the planned order of pairs
        const int wb = width_[blockB];
        const double* jb = jacobians_[static_cast<std::size_t>(terms_[b].slot)];
        const int* start = starts_.data() + startsOf_[static_cast<std::size_t>(pairOf_[pair++])];
        for (int c = 0; c < wb; ++c) {
          double* column = H + start[c];
          const int rows = a == b ? c + 1 : wa;
          for (int i = 0; i < rows; ++i) {
            double s = 0.0;
            for (int k = 0; k < r.rows; ++k) s += ja[k * wa + i] * jb[k * wb + c];
            column[i] += s;
          }
        }
      }
    }
  }
  return out_;
}

SparseNormalEquations sparseNormalEquations(const ceres::Problem& problem, const std::vector<double*>& order) {
  SparseNormalEquationsBuilder builder(problem, order);
  return builder.evaluate();
}

}  // namespace slipguard::graph
