// RinexObsReader over a list of files: nagoya's rover cut in two at an arbitrary epoch (the
// second piece gzipped, one epoch in both, listed out of order) reads as the whole file; headers
// that are not one receiver's are an error naming the file.
#include "observation_compare.h"
#include "rinex_split.h"
#include "test_support.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_obs_reader.h"

namespace slipguard::gnss {
namespace {

TEST(RinexObsFileList, TwoPiecesReadAsTheWholeFile) {
  SLIPGUARD_REQUIRE_SHARED(rover, "nagoya_static/rover.obs");
  const std::string dir = test::scratchDir();
  const test::RinexPieces pieces = test::splitRinex3(test::readFile(rover), 137, 1);
  test::writeFile(dir + "/rover_a.obs", pieces.first);
  test::writeFile(dir + "/rover_b.obs", pieces.second);
  ASSERT_EQ(test::runCommand("gzip -f '" + dir + "/rover_b.obs'"), 0);
  WarningLog warnings;
  warnings.setSink(nullptr);
  RinexObsReader joined({dir + "/rover_b.obs.gz", dir + "/rover_a.obs"}, &warnings);  // out of order
  std::vector<ObservationEpoch> epochs;
  for (ObservationEpoch e; joined.next(e);) epochs.push_back(e);
  const auto whole = test::readAllEpochs(rover);
  EXPECT_EQ(whole.size(), pieces.epochs);
  EXPECT_EQ(test::observationDifferences(whole, epochs), "");
  EXPECT_EQ(warnings.count("rinex_obs"), 1u);  // the epoch in both files, dropped once
  EXPECT_EQ(joined.skippedEpochs(), 1u);
  RinexObsReader single(rover);
  EXPECT_EQ(joined.header().types, single.header().types);
  EXPECT_EQ(joined.header().markerName, single.header().markerName);
}

TEST(RinexObsFileList, AnotherReceiversFileIsAnErrorNamingIt) {
  SLIPGUARD_REQUIRE_SHARED(rover, "nagoya_static/rover.obs");
  const std::string dir = test::scratchDir();
  test::RinexPieces pieces = test::splitRinex3(test::readFile(rover), 150);
  const std::size_t marker = pieces.second.find("MARKER NAME");
  ASSERT_NE(marker, std::string::npos);
  const std::size_t lineStart = pieces.second.rfind('\n', marker) + 1;
  pieces.second.replace(lineStart, 60, std::string("OTHER") + std::string(55, ' '));
  test::writeFile(dir + "/a.obs", pieces.first);
  test::writeFile(dir + "/b.obs", pieces.second);
  try {
    RinexObsReader joined({dir + "/a.obs", dir + "/b.obs"});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), dir + "/b.obs");
    EXPECT_NE(std::string(e.what()).find("MARKER NAME 'OTHER'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RinexObsReader(std::vector<std::string>{}), Error);
}

}  // namespace
}  // namespace slipguard::gnss
