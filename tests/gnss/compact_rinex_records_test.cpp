// CompactRinexDecoder on small hand-made records for what the reference pairs do not hold: the
// receiver clock offset line, an event record, a satellite that leaves and comes back, a blank
// observable, flags cleared with '&', the 2nd/3rd-order differences. The expected values are
// worked out by hand from the format's rules (Hatanaka 2008, section 3).
#include "rinex_obs_test_text.h"
#include "test_support.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/compact_rinex_decoder.h"
#include "slipguard/gnss/rinex_obs_reader.h"

#include <sstream>

namespace slipguard::gnss {
namespace {

using test::rinexLine;

std::string crinex3Header() {
  return rinexLine("3.0                 COMPACT RINEX FORMAT", "CRINEX VERS   / TYPE") +
         rinexLine("RNX2CRX ver.4.0.7                       28-Dec-21 01:01", "CRINEX PROG / DATE") +
         rinexLine("     3.04           OBSERVATION DATA    M: MIXED", "RINEX VERSION / TYPE") +
         rinexLine("G    2 C1C L1C", "SYS / # / OBS TYPES") +
         rinexLine("  2021    12    21     0     0    0.0000000     GPS", "TIME OF FIRST OBS") +
         rinexLine("", "END OF HEADER");
}

// The RINEX text the decoder gives, read by RinexObsReader.
std::vector<ObservationEpoch> decodeAndRead(const std::string& crinex) {
  std::istringstream in(crinex);
  CompactRinexDecoder decoder(in, "records.crx");
  std::string text;
  for (std::string line; decoder.nextLine(line);) text += line + "\n";
  std::istringstream rinex(text);
  test::QuietWarnings quiet;
  RinexObsReader reader(rinex, "records.rnx", &quiet.log);
  EXPECT_EQ(reader.skippedEpochs(), 0u) << text;
  return test::readAll(reader);
}

TEST(CompactRinexRecords, Crinex3ClockEventsAndSatellitesComingAndGoing) {
  const std::string crinex =
      crinex3Header() +
      // Epoch 1: clock 0.123456789012 s (order 2); G01 both observables (L1C LLI 1, SSI 5), G02 C1C only.
      "> 2021 12 21 00 00  0.0000000  0  2      G01G02\n"
      "2&123456789012\n"
      "3&20000000000 3&100000000000   15\n"
      "3&21000000000\n"
      // Epoch 2 (a difference: seconds "30", G02 -> G03): clock + 1000; G01 first differences,
      // its L1C LLI cleared ('&'); G02 gone; G03 new.
      "                   3                          3\n"
      "1000\n"
      "1000 -2000   &\n"
      "3&22000000000 3&110000000000\n"
      // An event (flag 4, one special record), copied.
      "> 2021 12 21 00 00 45.0000000  4  1\n" +
      rinexLine("AN EVENT", "COMMENT") +
      // Epoch 3, complete: no clock; G01 second differences; G02 back, started again.
      "> 2021 12 21 00 01  0.0000000  0  2      G01G02\n"
      "\n"
      "2000 3000\n"
      "3&21000500000 \n";
  const auto epochs = decodeAndRead(crinex);
  ASSERT_EQ(epochs.size(), 3u);
  EXPECT_NEAR(epochs[0].receiverClockOffset, 0.123456789012, 1e-13);
  EXPECT_NEAR(epochs[1].receiverClockOffset, 0.123456790012, 1e-13);
  EXPECT_EQ(epochs[2].receiverClockOffset, 0.0);
  EXPECT_NEAR(epochs[1].time - epochs[0].time, 30.0, 1e-9);
  EXPECT_NEAR(epochs[2].time - epochs[0].time, 60.0, 1e-9);

  const auto* g01 = epochs[0].find(SatId::parse("G01"));
  ASSERT_NE(g01, nullptr);
  EXPECT_DOUBLE_EQ(g01->find("C1C")->value, 20000000.000);
  EXPECT_DOUBLE_EQ(g01->find("L1C")->value, 100000000.000);
  EXPECT_EQ(g01->find("L1C")->lli, 1);
  EXPECT_EQ(g01->find("L1C")->ssi, 5);
  const auto* g02 = epochs[0].find(SatId::parse("G02"));
  ASSERT_NE(g02, nullptr);
  EXPECT_DOUBLE_EQ(g02->find("C1C")->value, 21000000.000);
  EXPECT_EQ(g02->find("L1C"), nullptr);  // blank

  g01 = epochs[1].find(SatId::parse("G01"));
  ASSERT_NE(g01, nullptr);
  EXPECT_DOUBLE_EQ(g01->find("C1C")->value, 20000001.000);
  EXPECT_DOUBLE_EQ(g01->find("L1C")->value, 99999998.000);
  EXPECT_EQ(g01->find("L1C")->lli, 0);
  EXPECT_EQ(g01->find("L1C")->ssi, 5);
  EXPECT_EQ(epochs[1].find(SatId::parse("G02")), nullptr);
  const auto* g03 = epochs[1].find(SatId::parse("G03"));
  ASSERT_NE(g03, nullptr);
  EXPECT_DOUBLE_EQ(g03->find("L1C")->value, 110000000.000);

  // Second differences: C1C 1000 + 2000 = 3000 from 20000001000; L1C -2000 + 3000 = 1000.
  g01 = epochs[2].find(SatId::parse("G01"));
  ASSERT_NE(g01, nullptr);
  EXPECT_DOUBLE_EQ(g01->find("C1C")->value, 20000004.000);
  EXPECT_DOUBLE_EQ(g01->find("L1C")->value, 99999999.000);
  g02 = epochs[2].find(SatId::parse("G02"));
  ASSERT_NE(g02, nullptr);
  EXPECT_DOUBLE_EQ(g02->find("C1C")->value, 21000500.000);
}

TEST(CompactRinexRecords, EventRecordIsCopied) {
  const std::string crinex = crinex3Header() + "> 2021 12 21 00 00 45.0000000  4  1\n" + rinexLine("AN EVENT", "COMMENT");
  std::istringstream in(crinex);
  CompactRinexDecoder decoder(in, "event.crx");
  std::vector<std::string> lines;
  for (std::string line; decoder.nextLine(line);) lines.push_back(line);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[lines.size() - 2], "> 2021 12 21 00 00 45.0000000  4  1");
  const std::string comment = rinexLine("AN EVENT", "COMMENT");
  EXPECT_EQ(lines.back(), comment.substr(0, comment.size() - 1));  // without its newline
}

TEST(CompactRinexRecords, ASatelliteBackWithoutItsInitialisationIsAnError) {
  const std::string crinex = crinex3Header() +
                             "> 2021 12 21 00 00  0.0000000  0  1      G01\n"
                             "\n"
                             "3&20000000000 3&100000000000\n"
                             "> 2021 12 21 00 00 30.0000000  0  1      G02\n"
                             "\n"
                             "3&21000000000\n"
                             "> 2021 12 21 00 01  0.0000000  0  1      G01\n"
                             "\n"
                             "1000 1000\n";  // G01 left at epoch 2: this must be "n&..."
  std::istringstream in(crinex);
  CompactRinexDecoder decoder(in, "back.crx");
  try {
    for (std::string line; decoder.nextLine(line);) {
    }
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 15);  // 6 header lines, then 3 per epoch
    EXPECT_NE(std::string(e.what()).find("without a preceding 'n&'"), std::string::npos) << e.what();
  }
}

TEST(CompactRinexRecords, Crinex1ClockInItsColumnsAndThirteenSatellites) {
  std::string sats;
  for (int i = 1; i <= 13; ++i) sats += (i < 10 ? "G0" : "G") + std::to_string(i);
  std::string crinex = rinexLine("1.0                 COMPACT RINEX FORMAT", "CRINEX VERS   / TYPE") +
                       rinexLine("RNX2CRX ver.4.0.7                       02-Jan-21 00:01", "CRINEX PROG / DATE") +
                       rinexLine("     2.11           OBSERVATION DATA    G (GPS)", "RINEX VERSION / TYPE") +
                       rinexLine("     2    L1    C1", "# / TYPES OF OBSERV") +
                       rinexLine("  2021     1     1     0     0    0.0000000     GPS", "TIME OF FIRST OBS") +
                       rinexLine("", "END OF HEADER") + "&21  1  1  0  0  0.0000000  0 13" + sats + "\n" +
                       "2&-123456789\n";
  for (int i = 1; i <= 13; ++i) crinex += "3&" + std::to_string(100000000000 + i) + " 3&20000000000 41\n";
  std::istringstream in(crinex);
  CompactRinexDecoder decoder(in, "thirteen.21d");
  std::string text;
  std::vector<std::string> lines;
  for (std::string line; decoder.nextLine(line);) lines.push_back(line), text += line + "\n";
  // RINEX 2.11 A2: 12 satellites on the epoch line, the clock F12.9 in columns 69-80, the 13th on
  // a continuation line from column 33.
  const auto header = std::find(lines.begin(), lines.end(), rinexLine("", "END OF HEADER").substr(0, 73));
  ASSERT_NE(header, lines.end());
  EXPECT_EQ(header[1].substr(68), "-0.123456789");
  EXPECT_EQ(header[2], std::string(32, ' ') + "G13");
  std::istringstream rinex(text);
  RinexObsReader reader(rinex, "thirteen.21o");
  const auto epochs = test::readAll(reader);
  ASSERT_EQ(epochs.size(), 1u);
  ASSERT_EQ(epochs[0].satellites.size(), 13u);
  EXPECT_NEAR(epochs[0].receiverClockOffset, -0.123456789, 1e-12);
  const auto* g13 = epochs[0].find(SatId::parse("G13"));
  ASSERT_NE(g13, nullptr);
  EXPECT_DOUBLE_EQ(g13->find("L1C")->value, 100000000.013);
  EXPECT_EQ(g13->find("L1C")->lli, 4);
  EXPECT_EQ(g13->find("L1C")->ssi, 1);
  EXPECT_DOUBLE_EQ(g13->find("C1C")->value, 20000000.000);
}

}  // namespace
}  // namespace slipguard::gnss
