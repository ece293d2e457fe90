#include "slipguard/graph/sparse_normal_equations.h"

#include "slipguard/core/error.h"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace slipguard::graph {
namespace {

BlockLayout checkedLayout(const ceres::Problem& problem, const std::vector<double*>& order) {
  for (double* b : order)
    if (problem.IsParameterBlockConstant(b)) throw Error("sparse normal equations: a constant block is listed");
  return BlockLayout(problem, order);
}

}  // namespace

SparseNormalEquationsBuilder::SparseNormalEquationsBuilder(const ceres::Problem& problem,
                                                           const std::vector<double*>& order)
    : layout_(checkedLayout(problem, order)), blocks_(problem, layout_) {
  std::vector<int> width(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    width[k] = problem.ParameterBlockTangentSize(order[k]);
    out_.column[order[k]] = {layout_.offset.at(order[k]), width[k]};
  }

  // The block pairs each residual block couples (lower block first), in the order evaluate()
  // meets them.
  std::unordered_map<std::uint64_t, int> pairIndex;
  pairIndex.reserve(8 * order.size());
  std::vector<std::pair<int, int>> blockPairs;
  std::vector<int> diagonalPair(order.size(), -1);
  pairOf_.reserve(2 * blocks_.termCount());
  for (const auto& r : blocks_.residuals()) {
    const ResidualBlocks::Term* terms = blocks_.termsOf(r);
    for (std::size_t a = 0; a < r.termCount; ++a)
      for (std::size_t b = 0; b < r.termCount; ++b) {
        const int lo = terms[a].block, hi = terms[b].block;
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
  }

  // H's pattern, column by column: for each block, the earlier blocks it is coupled with (and
  // itself), their rows in order; where each pair's rows start in each of its columns.
  std::vector<std::vector<int>> pairsInColumnBlock(order.size());
  for (int p = 0; p < static_cast<int>(blockPairs.size()); ++p)
    pairsInColumnBlock[static_cast<std::size_t>(blockPairs[static_cast<std::size_t>(p)].second)].push_back(p);
  startsOf_.resize(blockPairs.size());
  std::size_t startCount = 0;
  for (std::size_t p = 0; p < blockPairs.size(); ++p) {
    startsOf_[p] = startCount;
    startCount += static_cast<std::size_t>(width[static_cast<std::size_t>(blockPairs[p].second)]);
  }
  starts_.resize(startCount);
  const auto first = [&](std::size_t block) { return static_cast<int>(layout_.offset.at(order[block])); };
  std::vector<int> outer(static_cast<std::size_t>(layout_.size) + 1, 0), inner;
  for (std::size_t hi = 0; hi < order.size(); ++hi) {
    auto& pairs = pairsInColumnBlock[hi];
    std::sort(pairs.begin(), pairs.end(), [&](int x, int y) {
      return blockPairs[static_cast<std::size_t>(x)].first < blockPairs[static_cast<std::size_t>(y)].first;
    });
    for (int c = 0; c < width[hi]; ++c) {
      for (const int p : pairs) {
        const std::size_t lo = static_cast<std::size_t>(blockPairs[static_cast<std::size_t>(p)].first);
        starts_[startsOf_[static_cast<std::size_t>(p)] + static_cast<std::size_t>(c)] = static_cast<int>(inner.size());
        const int rows = lo == hi ? c + 1 : width[lo];
        for (int r = 0; r < rows; ++r) inner.push_back(first(lo) + r);
      }
      if (inner.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw Error("sparse normal equations: more non-zeros than a 32-bit index holds");
      outer[static_cast<std::size_t>(first(hi) + c) + 1] = static_cast<int>(inner.size());
    }
  }
  out_.H.resize(layout_.size, layout_.size);
  out_.H.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), out_.H.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), out_.H.innerIndexPtr());
  std::fill(out_.H.valuePtr(), out_.H.valuePtr() + out_.H.nonZeros(), 0.0);
  out_.g = Eigen::VectorXd::Zero(layout_.size);
}

const SparseNormalEquations& SparseNormalEquationsBuilder::evaluate() {
  double* H = out_.H.valuePtr();
  std::fill(H, H + out_.H.nonZeros(), 0.0);
  out_.g.setZero();
  std::size_t pair = 0;
  out_.cost = blocks_.evaluate([&](const ResidualBlocks::Residual& r, const double* residual, const double* const* jacobians) {
    const ResidualBlocks::Term* terms = blocks_.termsOf(r);
    for (std::size_t a = 0; a < r.termCount; ++a) {
      const int wa = terms[a].width;
      const double* ja = jacobians[a];  // rows x wa, row-major
      for (int c = 0; c < wa; ++c) {
        double s = 0.0;
        for (int k = 0; k < r.rows; ++k) s += ja[k * wa + c] * residual[k];
        out_.g(terms[a].column + c) += s;
      }
      for (std::size_t b = 0; b < r.termCount; ++b) {
        if (terms[a].block > terms[b].block || (a != b && terms[a].block == terms[b].block)) continue;  // as planned
        const int wb = terms[b].width;
        const double* jb = jacobians[b];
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
  });
  return out_;
}

SparseNormalEquations sparseNormalEquations(const ceres::Problem& problem, const std::vector<double*>& order) {
  SparseNormalEquationsBuilder builder(problem, order);
  builder.evaluate();
  return std::move(builder).take();
}

}  // namespace slipguard::graph
