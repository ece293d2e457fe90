#include "slipguard/graph/time_blocks.h"

#include <functional>
#include <map>
#include <utility>

namespace slipguard::graph {

std::vector<std::vector<std::size_t>> timeBlocks(const std::vector<int>& epochs, int maxGapEpochs, std::size_t maxCount) {
  std::map<int, std::vector<std::size_t>> byEpoch;
  for (std::size_t k = 0; k < epochs.size(); ++k) byEpoch[epochs[k]].push_back(k);
  const std::vector<std::pair<int, std::vector<std::size_t>>> groups(byEpoch.begin(), byEpoch.end());
  std::vector<std::vector<std::size_t>> blocks;
  // groups [lo, hi): one block, or cut at its widest gap (the first of equal ones).
  std::function<void(std::size_t, std::size_t)> cut = [&](std::size_t lo, std::size_t hi) {
    std::size_t count = 0, widestAt = lo;
    int widest = -1;
    for (std::size_t i = lo; i < hi; ++i) {
      count += groups[i].second.size();
      if (i > lo && groups[i].first - groups[i - 1].first > widest) widest = groups[i].first - groups[i - 1].first, widestAt = i;
    }
    if (hi - lo > 1 && (count > maxCount || widest > maxGapEpochs)) {
      cut(lo, widestAt);
      cut(widestAt, hi);
      return;
    }
    blocks.emplace_back();
    for (std::size_t i = lo; i < hi; ++i) blocks.back().insert(blocks.back().end(), groups[i].second.begin(), groups[i].second.end());
  };
  if (!groups.empty()) cut(0, groups.size());
  return blocks;
}

}  // namespace slipguard::graph
