// RinexObsReader over a list of files: nagoya's rover cut in two at an arbitrary epoch (the
// second piece gzipped, one epoch in both, listed out of order) reads as the whole file; headers
// that are not one receiver's are an error naming the file; pieces with other observation types
// are joined code by code.
#include "observation_compare.h"
#include "rinex_split.h"
#include "test_support.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rinex_obs_writer.h"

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

TEST(RinexObsFileList, PiecesWithOtherObservationTypesJoinByCode) {
  SLIPGUARD_REQUIRE_SHARED(rover, "nagoya_static/rover.obs");
  const std::string dir = test::scratchDir();
  const std::size_t at = 200;
  const test::RinexPieces pieces = test::splitRinex3(test::readFile(rover), at);
  test::writeFile(dir + "/a.obs", pieces.first);
  test::writeFile(dir + "/b_full.obs", pieces.second);
  // The second piece without GPS's first observation type, and so with other columns.
  RinexObsReader full(dir + "/b_full.obs");
  ObservationHeader header = full.header();
  ASSERT_GE(header.types['G'].size(), 2u);
  const std::string dropped = header.types['G'].front();
  header.types['G'].erase(header.types['G'].begin());
  {
    RinexObsWriter writer(dir + "/b.obs", header);
    for (ObservationEpoch e; full.next(e);) {
      for (auto& sat : e.satellites)
        if (sat.sat.systemChar() == 'G') sat.values.erase(dropped);
      writer.write(e);
    }
    writer.close();
  }
  RinexObsReader joined({dir + "/a.obs", dir + "/b.obs"});
  std::vector<ObservationEpoch> epochs;
  for (ObservationEpoch e; joined.next(e);) epochs.push_back(e);
  auto expected = test::readAllEpochs(rover);
  for (std::size_t i = at; i < expected.size(); ++i)
    for (auto& sat : expected[i].satellites)
      if (sat.sat.systemChar() == 'G') sat.values.erase(dropped);
  EXPECT_EQ(test::observationDifferences(expected, epochs), "") << "without " << dropped << " from epoch " << at;
  const auto& types = joined.header().types.at('G');
  EXPECT_NE(std::find(types.begin(), types.end(), dropped), types.end());  // the union of both pieces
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
