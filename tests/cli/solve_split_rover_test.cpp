// `slipguard solve` with the rover as a list of files: nagoya's rover cut in two at an arbitrary
// epoch (one epoch in both pieces, the second gzipped) solves exactly as the whole file, in batch
// and window mode: the same solution.pos (but for the header lines naming the input files),
// ambiguities, slips, states and residuals.
#include "rinex_split.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <vector>

using namespace slipguard;

namespace {

// `text` without the lines that name the input files ("% inp file  : ...").
std::string withoutInputNames(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("% inp file", 0) != 0) out += line + "\n";
  return out;
}

}  // namespace

TEST(SolveSplitRover, TwoPiecesSolveAsTheWholeFile) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string out = test::scratchDir();
  const test::RinexPieces pieces = test::splitRinex3(test::readFile(dir + "/rover.obs"), 137, 1);
  test::writeFile(out + "/rover_a.obs", pieces.first);
  test::writeFile(out + "/rover_b.obs", pieces.second);
  ASSERT_EQ(test::runCommand("gzip -f '" + out + "/rover_b.obs'"), 0);
  const std::string rest = "base: " + dir + "/base.obs\nnav: [" + dir +
                           "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\n"
                           "systems: [G, E, C, J]\nfrequencies: 2\n";
  test::writeFile(out + "/whole.yaml", "rover: " + dir + "/rover.obs\n" + rest);
  test::writeFile(out + "/split.yaml", "rover: [rover_a.obs, rover_b.obs.gz]\n" + rest);
  // Batch, and the window, which reads the epochs as it goes.
  for (const std::string mode : {"batch", "window"}) {
    SCOPED_TRACE(mode);
    const std::string w = out + "/whole_" + mode, p = out + "/split_" + mode;
    std::string log;
    ASSERT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/whole.yaml --mode " + mode + " --out " + w, &log), 0)
        << log;
    ASSERT_EQ(test::runCommand(test::slipguardBinary() + " solve " + out + "/split.yaml --mode " + mode + " --out " + p, &log), 0)
        << log;
    EXPECT_NE(log.find("rinex_obs=1"), std::string::npos) << log;  // the epoch in both pieces, dropped once
    const std::string whole = test::readFile(w + "/solution.pos");
    const std::string split = test::readFile(p + "/solution.pos");
    ASSERT_FALSE(whole.empty());
    EXPECT_EQ(withoutInputNames(whole), withoutInputNames(split));
    EXPECT_NE(whole, split);  // the input lines do differ: the comparison above is not of a file with itself
    const std::vector<std::string> files =
        mode == "batch" ? std::vector<std::string>{"ambiguities.csv", "slips.csv", "states.csv", "residuals.csv"}
                        : std::vector<std::string>{"slips.csv", "solution_lagged.pos"};
    for (const auto& f : files) {
      ASSERT_TRUE(std::filesystem::exists(w + "/" + f)) << f;
      EXPECT_EQ(withoutInputNames(test::readFile(w + "/" + f)), withoutInputNames(test::readFile(p + "/" + f))) << f;
    }
  }
}
