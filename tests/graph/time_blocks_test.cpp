// timeBlocks: cut at gaps wider than the limit, then at the widest gaps down to the size limit,
// never through one epoch.
#include "slipguard/graph/time_blocks.h"

#include <gtest/gtest.h>

namespace slipguard::graph {
namespace {

using Blocks = std::vector<std::vector<std::size_t>>;

TEST(TimeBlocks, CutsAtWideGapsThenAtTheWidestUntilSmallEnough) {
  // Epochs of items 0..7 (not in order): 10 10 11 | 40 41 | 90 | 95 96.
  const std::vector<int> epochs = {41, 10, 90, 11, 10, 95, 40, 96};
  EXPECT_EQ(timeBlocks(epochs, 1000, 100), (Blocks{{1, 4, 3, 6, 0, 2, 5, 7}}));
  EXPECT_EQ(timeBlocks(epochs, 30, 100), (Blocks{{1, 4, 3, 6, 0}, {2, 5, 7}}));  // only the 49 epochs' gap
  EXPECT_EQ(timeBlocks(epochs, 20, 100), (Blocks{{1, 4, 3}, {6, 0}, {2, 5, 7}}));  // and the 29
  EXPECT_EQ(timeBlocks(epochs, 1000, 5), (Blocks{{1, 4, 3, 6, 0}, {2, 5, 7}}));    // widest gap (49) first
  EXPECT_EQ(timeBlocks(epochs, 1000, 2), (Blocks{{1, 4}, {3}, {6, 0}, {2}, {5, 7}}));
}

TEST(TimeBlocks, NeverCutsOneEpoch) {
  const std::vector<int> epochs(7, 12);
  EXPECT_EQ(timeBlocks(epochs, 0, 2), (Blocks{{0, 1, 2, 3, 4, 5, 6}}));
  EXPECT_TRUE(timeBlocks({}, 10, 10).empty());
}

}  // namespace
}  // namespace slipguard::graph
