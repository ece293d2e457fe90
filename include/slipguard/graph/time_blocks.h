#pragma once
// Items (jumps, ambiguities) grouped by their epoch into blocks decided together: cut where the
// epochs lie more than `maxGapEpochs` apart, then at the widest gaps until no block holds more
// than `maxCount`; the items of one epoch are never cut apart. The batch's integer decisions are
// made per block: one LAMBDA over a whole session's ambiguities costs the cube of their number
// (its decorrelation), while items far apart in time are nearly uncorrelated.
#include <cstddef>
#include <vector>

namespace slipguard::graph {

/// Blocks of indices into `epochs` (each block in ascending epoch, the blocks in time order).
std::vector<std::vector<std::size_t>> timeBlocks(const std::vector<int>& epochs, int maxGapEpochs, std::size_t maxCount);

}  // namespace slipguard::graph
