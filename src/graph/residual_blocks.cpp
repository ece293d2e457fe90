#include "slipguard/graph/residual_blocks.h"

#include "slipguard/core/error.h"

#include <ceres/cost_function.h>

#include <algorithm>

namespace slipguard::graph {

BlockLayout::BlockLayout(const ceres::Problem& problem, std::vector<double*> blocksIn) : blocks(std::move(blocksIn)) {
  for (double* b : blocks) {
    if (!offset.emplace(b, size).second) throw Error("normal equations: a parameter block is listed twice");
    size += problem.ParameterBlockTangentSize(b);
  }
}

ResidualBlocks::ResidualBlocks(const ceres::Problem& problem, const BlockLayout& layout) : problem_(problem) {
  std::unordered_map<const double*, int> index;
  index.reserve(layout.blocks.size());
  for (std::size_t k = 0; k < layout.blocks.size(); ++k) index.emplace(layout.blocks[k], static_cast<int>(k));
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  residuals_.reserve(ids.size());
  terms_.reserve(3 * ids.size());  // a DD carrier's position and two arcs; most factors fewer
  std::vector<double*> touched;
  std::size_t scratchSize = 0;
  for (const auto id : ids) {
    problem.GetParameterBlocksForResidualBlock(id, &touched);
    Residual r{id, problem.GetCostFunctionForResidualBlock(id)->num_residuals(), static_cast<int>(touched.size()),
               terms_.size(), 0};
    std::size_t need = static_cast<std::size_t>(r.rows);
    for (std::size_t k = 0; k < touched.size(); ++k) {
      const auto it = index.find(touched[k]);
      if (it == index.end()) {  // constant blocks are not in the layout, and get no column
        if (problem.IsParameterBlockConstant(touched[k])) continue;
        throw Error("normal equations: a residual block touches a block not in the layout");
      }
      const int width = problem.ParameterBlockTangentSize(touched[k]);
      terms_.push_back({static_cast<int>(k), it->second, layout.offset.at(touched[k]), width});
      need += static_cast<std::size_t>(r.rows * width);
    }
    r.termCount = terms_.size() - r.firstTerm;
    scratchSize = std::max(scratchSize, need);
    residuals_.push_back(r);
  }
  scratch_.resize(scratchSize);
}

double ResidualBlocks::evaluate(const Visit& visit) const {
  double total = 0.0;
  for (const Residual& r : residuals_) {
    slots_.assign(static_cast<std::size_t>(r.parameterCount), nullptr);
    jacobians_.resize(r.termCount);
    double* next = scratch_.data() + r.rows;
    for (std::size_t t = 0; t < r.termCount; ++t) {
      const Term& term = terms_[r.firstTerm + t];
      slots_[static_cast<std::size_t>(term.slot)] = next;
      jacobians_[t] = next;
      next += r.rows * term.width;
    }
    double cost = 0.0;
    if (!problem_.EvaluateResidualBlock(r.id, true, &cost, scratch_.data(), slots_.data()))
      throw Error("normal equations: a residual block could not be evaluated at the current values");
    total += cost;
    visit(r, scratch_.data(), jacobians_.data());
  }
  return total;
}

}  // namespace slipguard::graph
