// EpochPairReader: rover epochs paired with base epochs of the same time, on built files with
// different rates and gaps, and on the real rover/base pairs.
#include "rinex_obs_test_text.h"
#include "test_support.h"

#include "slipguard/gnss/double_difference_pairing.h"
#include "slipguard/gnss/rinex_obs_reader.h"

#include <sstream>

namespace slipguard::gnss {
namespace {

std::string file(const std::vector<double>& seconds) {
  std::string text = test::rinex3Header();
  for (double s : seconds) {
    char line[64];
    std::snprintf(line, sizeof line, "> 2024 06 24 08 20%11.7f  0  1\n", s);
    text += line + std::string("G05") + test::rinexField(s) + "\n";
  }
  return text;
}

TEST(EpochPairReader, PairsEqualTimesAcrossRatesGapsAndClockTags) {
  // Rover at 1 Hz with a gap at 3 s; base at 2 Hz, tagged 2 ms late, missing 5 s.
  std::istringstream roverText(file({0, 1, 2, 4, 5, 6}));
  std::istringstream baseText(file({0.002, 0.502, 1.002, 1.502, 2.002, 2.502, 3.002, 3.502, 4.002, 4.502, 6.002}));
  RinexObsReader rover(roverText, "rover.obs"), base(baseText, "base.obs");
  EpochPairReader pairs(rover, base);
  ObservationEpoch r, b;
  std::vector<double> matched;
  while (pairs.next(r, b)) {
    EXPECT_NEAR(b.time - r.time, 0.002, 1e-9);
    matched.push_back(r.satellites[0].find("C1C")->value);
  }
  EXPECT_EQ(matched, (std::vector<double>{0, 1, 2, 4, 6}));
  EXPECT_EQ(pairs.pairs(), 5u);
  EXPECT_EQ(pairs.unmatchedRoverEpochs(), 1u);  // 5 s
}

TEST(EpochPairReader, RealRoverBasePairs) {
  struct Case {
    const char* rover;
    const char* base;
    std::size_t pairs;
  };
  for (const Case& c : {Case{"nagoya_static/rover.obs", "nagoya_static/base.obs", 301},
                        Case{"geonet_0759_3040/07590920.05o", "geonet_0759_3040/30400920.05o", 120},
                        Case{"sept_3034/SEPT265G.21O", "sept_3034/3034265G.21O", 360},
                        Case{"sim_drive_a/rover.obs", "sim_drive_a/base.obs", 368}}) {
    const std::string roverPath = test::sharedData(c.rover), basePath = test::sharedData(c.base);
    if (roverPath.empty() || basePath.empty()) GTEST_SKIP() << "shared data not found: " << c.rover;
    RinexObsReader rover(roverPath), base(basePath);
    EpochPairReader pairs(rover, base);
    ObservationEpoch r, b;
    while (pairs.next(r, b)) ASSERT_LE(std::fabs(b.time - r.time), 0.025);
    EXPECT_EQ(pairs.pairs(), c.pairs) << c.rover;
  }
}

}  // namespace
}  // namespace slipguard::gnss
