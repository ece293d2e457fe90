// The integer-level check of fixed DDs (io/ambiguity_scoring.h) on small hand-made files: the
// truth at each arc's start, a repaired slip in the batch's form (one arc across it) and the
// window's (a new arc held against the old one), a common-shift repair, and bad input.
#include "slipguard/core/error.h"
#include "slipguard/io/ambiguity_scoring.h"
#include "test_support.h"

using namespace slipguard;

namespace {

// G01 L1C slips by +3 at t = 105; G02 is the reference. Base integers 2 and 1.
const char* kTruth =
    "gpst,receiver,sat,signal,integer\n"
    "100.000,rover,G01,L1C,10\n"
    "100.000,rover,G02,L1C,7\n"
    "100.000,base,G01,L1C,2\n"
    "100.000,base,G02,L1C,1\n"
    "105.000,rover,G01,L1C,13\n";

const char* kHeader =
    "arc,sat,signal,base_signal,first_gpst,last_gpst,epochs,start,ref_arc,float_dd_cycles,sigma_cycles,"
    "fixed_dd_cycles\n";

}  // namespace

TEST(AmbiguityScoring, FixedDdsAgainstTheIntegersAtEachArcsStart) {
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/truth.csv", kTruth);
  // Batch: one G01 arc across the repaired slip, its integer the one at its start (8 - 6 = 2).
  // Window: G01's arc ends at the slip; the new arc (11 - 6 = 5) is held against the old one
  // (DD = the repair, 3) in the class of G02; here fixed one cycle off.
  test::writeFile(dir + "/batch.csv", std::string(kHeader) +
                                          "0,G02,L1C,L1C,100.000000,110.000000,11,first,0,0,0,0\n"
                                          "1,G01,L1C,L1C,100.000000,110.000000,11,first,0,2.01,0.01,2\n");
  test::writeFile(dir + "/window.csv", std::string(kHeader) +
                                           "0,G02,L1C,L1C,100.000000,110.000000,11,first,0,0,,\n"
                                           "1,G01,L1C,L1C,100.000000,104.000000,5,first,0,,,2\n"
                                           "2,G01,L1C,L1C,105.000000,110.000000,6,loss_of_lock,0,4.02,,4\n");
  const io::AmbiguityTruthTable table(io::readAmbiguitiesTruthCsv(dir + "/truth.csv"));
  const auto truth = io::simulatedDdTruth(table, {});
  const io::AmbiguityScore batch = io::scoreFixedDds(io::readAmbiguitiesCsv(dir + "/batch.csv"), truth);
  EXPECT_EQ(batch.fixedDd, 1u);
  EXPECT_EQ(batch.right, 1u);
  EXPECT_EQ(batch.wrong, 0u);
  const io::AmbiguityScore window = io::scoreFixedDds(io::readAmbiguitiesCsv(dir + "/window.csv"), truth);
  EXPECT_EQ(window.fixedDd, 2u);
  EXPECT_EQ(window.right, 1u);
  ASSERT_EQ(window.wrong, 1u);
  EXPECT_EQ(window.wrongDds[0].arc.arc, 2);
  EXPECT_EQ(window.wrongDds[0].fixed - window.wrongDds[0].truth, -1);  // 4 against 5
  // A carrier the truth does not have is unknown, not wrong.
  test::writeFile(dir + "/other.csv", std::string(kHeader) +
                                          "0,G02,L1C,L1C,100.000000,110.000000,11,first,0,0,0,0\n"
                                          "1,G09,L1C,L1C,100.000000,110.000000,11,first,0,2.01,0.01,2\n");
  const io::AmbiguityScore other = io::scoreFixedDds(io::readAmbiguitiesCsv(dir + "/other.csv"), truth);
  EXPECT_EQ(other.unknown, 1u);
  EXPECT_EQ(other.wrong, 0u);
}

// Every GPS L1 carrier lost at 200 s: both come back with new integers (G01 20, G02 40; jumps
// +7 and +33) and the repair sets the common shift through a pivot rounded 2 cycles off (9 and
// 35): every arc starting after it carries +2 in its SD, and its DD against an arc from before
// the outage is right only with that shift.
TEST(AmbiguityScoring, ArcsAfterACommonShiftCarryItsExtraCycles) {
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/truth.csv", std::string(kTruth) + "200.000,rover,G01,L1C,20\n200.000,rover,G02,L1C,40\n"
                                                            "200.000,rover,G03,L1C,50\n200.000,base,G03,L1C,0\n");
  const io::AmbiguityTruthTable table(io::readAmbiguitiesTruthCsv(dir + "/truth.csv"));
  std::vector<io::SlipDecision> d(2);
  d[0] = {GpsTime(200, 0), "G01", "L1C", "lli", "repaired", 1, 1, 9.1, 9L, "common_shift"};
  d[1] = {GpsTime(200, 0), "G02", "L1C", "lli", "repaired", 1, 1, 35.1, 35L, "common_shift"};
  // G03 rises at 200 s (a new arc, 50 - 0): against G02's arc from 100 s (6), truth 44 + 2.
  test::writeFile(dir + "/amb.csv", std::string(kHeader) +
                                        "0,G02,L1C,L1C,100.000000,300.000000,190,first,0,0,0,0\n"
                                        "1,G03,L1C,L1C,200.000000,300.000000,101,first,0,46.0,0.01,46\n");
  const auto rows = io::readAmbiguitiesCsv(dir + "/amb.csv");
  const auto shifts = io::commonShifts(d, table, rows);
  ASSERT_EQ(shifts.size(), 1u);
  EXPECT_EQ(shifts[0].system, 'G');
  EXPECT_EQ(shifts[0].cycles, 2);
  EXPECT_EQ(io::scoreFixedDds(rows, io::simulatedDdTruth(table, shifts)).right, 1u);
  EXPECT_EQ(io::scoreFixedDds(rows, io::simulatedDdTruth(table, {})).wrong, 1u);
}

TEST(AmbiguityScoring, BadInputNamesTheFileAndLine) {
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/truth.csv", "gpst,receiver,sat,signal,integer\n100.0,rover,G01,L1C,10\n100.0,plane,G01,L1C,3\n");
  try {
    io::readAmbiguitiesTruthCsv(dir + "/truth.csv");
    FAIL() << "a receiver other than rover or base was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("truth.csv:3"), std::string::npos) << e.what();
  }
  test::writeFile(dir + "/half.csv", "gpst,receiver,sat,signal,integer\n100.0,rover,G01,L1C,10.5\n");
  EXPECT_THROW(io::readAmbiguitiesTruthCsv(dir + "/half.csv"), Error);
  test::writeFile(dir + "/amb.csv", std::string(kHeader) + "0,G02,L1C,L1C,100.000000,110.000000,11,first,7,0,0,0\n");
  try {
    io::readAmbiguitiesCsv(dir + "/amb.csv");
    FAIL() << "a ref_arc outside the file was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("amb.csv"), std::string::npos) << e.what();
  }
}
