// The writer on real files (RINEX 3.04 from a u-blox and a Septentrio receiver, RINEX 2.10 from
// GEONET): read, write (always RINEX 3.04), read again: every epoch, observation, LLI and SSI
// and the header fields the reader keeps must come back. inject-slips relies on it.
#include "gnss/observation_compare.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "test_support.h"

using namespace slipguard;

namespace {

void expectRoundTrip(const std::string& path) {
  gnss::RinexObsReader reader(path);
  const gnss::ObservationHeader header = reader.header();
  std::vector<gnss::ObservationEpoch> epochs;
  for (gnss::ObservationEpoch e; reader.next(e);) epochs.push_back(e);
  ASSERT_GT(epochs.size(), 100u) << path;
  const std::string copy = test::scratchDir() + "/copy.obs";
  gnss::RinexObsWriter writer(copy, header);
  for (const auto& e : epochs) writer.write(e);
  writer.close();

  gnss::RinexObsReader again(copy);
  const gnss::ObservationHeader& h = again.header();
  EXPECT_EQ(h.version, 3.04);
  EXPECT_EQ(h.types, header.types);
  // The Trimble file has no MARKER NAME line; the writer names the marker UNKNOWN then.
  EXPECT_EQ(h.markerName, header.markerName.empty() ? "UNKNOWN" : header.markerName);
  EXPECT_EQ(h.receiverType, header.receiverType);
  EXPECT_EQ(h.antennaType, header.antennaType);
  EXPECT_TRUE(h.approxPosition.isApprox(header.approxPosition, 1e-12)) << h.approxPosition.transpose();
  EXPECT_EQ(h.antennaDeltaHen, header.antennaDeltaHen);
  EXPECT_EQ(h.interval, header.interval);
  EXPECT_EQ(h.firstObservation, header.firstObservation);
  EXPECT_EQ(h.glonassChannels, header.glonassChannels);
  EXPECT_EQ(h.phaseShifts, header.phaseShifts);
  std::vector<gnss::ObservationEpoch> back;
  for (gnss::ObservationEpoch e; again.next(e);) back.push_back(e);
  EXPECT_EQ(again.warnings().total(), 0u) << again.warnings().summary();
  EXPECT_EQ(test::observationDifferences(epochs, back), "") << path;
}

}  // namespace

TEST(RinexObsRoundTrip, NagoyaRoverRinex304) {
  SLIPGUARD_REQUIRE_SHARED(path, "nagoya_static/rover.obs");
  expectRoundTrip(path);
}

TEST(RinexObsRoundTrip, SeptentrioRinex304) {
  SLIPGUARD_REQUIRE_SHARED(path, "sept_3034/SEPT265G.21O");
  expectRoundTrip(path);
}

TEST(RinexObsRoundTrip, SeptentrioSecondReceiverRinex304) {
  SLIPGUARD_REQUIRE_SHARED(path, "sept_3034/3034265G.21O");
  expectRoundTrip(path);
}

TEST(RinexObsRoundTrip, GeonetRinex210AsRinex304) {
  SLIPGUARD_REQUIRE_SHARED(path, "geonet_0759_3040/30400920.05o");
  expectRoundTrip(path);
}
