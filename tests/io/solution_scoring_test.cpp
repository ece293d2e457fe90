#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/solution_scoring.h"
#include "test_support.h"

using namespace slipguard;

namespace {
const Eigen::Vector3d kOrigin = geodeticToEcef({0.6, 2.4, 50.0});
}

TEST(SolutionScoring, AccuracyInLocalFrame) {
  // Four epochs: two fixed at 1 cm and 20 cm east (one wrong fix), one float 3 m north, one
  // single 4 m up; truth is a fixed point.
  std::vector<io::SolutionPoint> sol;
  const double east[] = {0.01, 0.20, 0.0, 0.0}, north[] = {0, 0, 3.0, 0}, up[] = {0, 0, 0, 4.0};
  const int q[] = {1, 1, 2, 5};
  for (int i = 0; i < 4; ++i)
    sol.push_back({GpsTime(100 + i, 0.0), enuToEcef({east[i], north[i], up[i]}, kOrigin), q[i]});
  const auto score = io::scoreAccuracy(sol, [](const GpsTime&) { return std::optional<Eigen::Vector3d>(kOrigin); });
  EXPECT_EQ(score.epochs, 4u);
  EXPECT_EQ(score.fixed, 2u);
  EXPECT_DOUBLE_EQ(score.fixRate, 0.5);
  EXPECT_NEAR(score.horizontalRms, std::sqrt((0.01 * 0.01 + 0.04 + 9.0) / 4), 1e-6);
  EXPECT_NEAR(score.verticalRms, 2.0, 1e-6);
  EXPECT_NEAR(score.horizontalP95, 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(score.wrongFixRate, 0.5);
}

TEST(SolutionScoring, ImuOnlyEpochsAreScoredApart) {
  // Two fixed epochs at 1 cm east and two IMU-only (Q 7) at 3 and 4 cm north.
  std::vector<io::SolutionPoint> sol;
  const double east[] = {0.01, 0.01, 0.0, 0.0}, north[] = {0, 0, 0.03, 0.04};
  const int q[] = {1, 1, 7, 7};
  for (int i = 0; i < 4; ++i) sol.push_back({GpsTime(100 + i, 0.0), enuToEcef({east[i], north[i], 0.0}, kOrigin), q[i]});
  const auto score = io::scoreAccuracy(sol, [](const GpsTime&) { return std::optional<Eigen::Vector3d>(kOrigin); });
  EXPECT_EQ(score.epochs, 2u);
  EXPECT_DOUBLE_EQ(score.fixRate, 1.0);
  EXPECT_NEAR(score.horizontalRms, 0.01, 1e-6);
  EXPECT_EQ(score.bridged, 2u);
  EXPECT_NEAR(score.bridgedHorizontalRms, std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 2), 1e-6);
  EXPECT_NEAR(score.bridgedHorizontalMax, 0.04, 1e-6);
}

TEST(SolutionScoring, SlipMatching) {
  std::vector<io::SlipTruth> truth = {{GpsTime(10, 0), "G05", "L1C", 3, 0, "injected"},
                                      {GpsTime(20, 0), "E11", "L5Q", -1, 1, "injected"},
                                      {GpsTime(30, 0), "C23", "L2I", 7, 1, "reacquisition"},
                                      {GpsTime(40, 0), "G07", "L2W", 2, 0, "injected"}};
  std::vector<io::SlipDecision> d(5);
  d[0] = {GpsTime(10, 0), "G05", "L1C", "robust", "repaired", 9, 3, 3.1, 3L, ""};    // exact
  d[1] = {GpsTime(20, 0.2), "E11", "L5Q", "gf", "repaired", 9, 3, -2.0, -2L, ""};    // detected, wrong repair
  d[2] = {GpsTime(30, 0), "C23", "L2I", "lli", "new_arc", 9, 3, 0, {}, ""};         // reacquisition: not false
  d[3] = {GpsTime(50, 0), "G09", "L1C", "robust", "new_arc", 9, 3, 0, {}, ""};      // false alarm
  d[4] = {GpsTime(40, 0), "G07", "L2W", "robust", "rejected", 9, 3, 0, {}, ""};     // cleared: G07 missed
  const auto s = io::scoreSlips(d, truth);
  EXPECT_EQ(s.injected, 3u);
  EXPECT_EQ(s.detected, 2u);
  EXPECT_EQ(s.repairedExact, 1u);
  EXPECT_EQ(s.falseAlarms, 1u);
  EXPECT_EQ(s.missed, 1u);
}

TEST(SolutionScoring, SizeClassesOfSlips) {
  EXPECT_EQ(io::slipSizeClass(1), 0);
  EXPECT_EQ(io::slipSizeClass(-1), 0);
  EXPECT_EQ(io::slipSizeClass(-2), 1);
  EXPECT_EQ(io::slipSizeClass(3), 2);
  EXPECT_EQ(io::slipSizeClass(-5), 2);
  EXPECT_EQ(io::slipSizeClass(6), 3);
  EXPECT_EQ(io::slipSizeClass(-40), 3);
}

TEST(SolutionScoring, SlipScoresBySize) {
  // One slip of each size class and a second 1-cycle one; a reacquisition is not in any class.
  const std::vector<io::SlipTruth> truth = {{GpsTime(10, 0), "G05", "L1C", 1, 0, "injected"},
                                            {GpsTime(11, 0), "G07", "L1C", -1, 0, "injected"},
                                            {GpsTime(12, 0), "G09", "L2W", -2, 0, "injected"},
                                            {GpsTime(13, 0), "E11", "L5Q", 4, 0, "injected"},
                                            {GpsTime(14, 0), "C23", "L2I", -9, 0, "injected"},
                                            {GpsTime(15, 0), "C25", "L2I", 3, 1, "reacquisition"}};
  std::vector<io::SlipDecision> d(5);
  d[0] = {GpsTime(10, 0), "G05", "L1C", "gf", "repaired", 9, 3, 1.1, 1L, ""};     // 1: exact
  d[1] = {GpsTime(12, 0), "G09", "L2W", "gf", "repaired", 9, 3, -3.0, -3L, ""};   // 2: wrong repair
  d[2] = {GpsTime(13, 0), "E11", "L5Q", "gf", "new_arc", 9, 3, 4.2, {}, ""};      // 3-5: new arc
  d[3] = {GpsTime(14, 0), "C23", "L2I", "gf", "repaired", 9, 3, -9.0, -9L, ""};   // >5: exact
  d[4] = {GpsTime(15, 0), "C25", "L2I", "lli", "repaired", 9, 3, 3.0, 3L, ""};    // reacquisition
  const auto s = io::scoreSlips(d, truth);
  const std::size_t injected[4] = {2, 1, 1, 1}, detected[4] = {1, 1, 1, 1}, exact[4] = {1, 0, 0, 1};
  for (int c = 0; c < 4; ++c) {
    SCOPED_TRACE(io::kSlipSizeClasses[c]);
    EXPECT_EQ(s.bySize[c].injected, injected[c]);
    EXPECT_EQ(s.bySize[c].detected, detected[c]);
    EXPECT_EQ(s.bySize[c].repairedExact, exact[c]);
  }
  EXPECT_EQ(s.injected, 5u);
  EXPECT_EQ(s.repairedExact, 2u);
}

TEST(SolutionScoring, OutageClassesOfReacquisitions) {
  EXPECT_EQ(io::outageClass(0.0), 0);
  EXPECT_EQ(io::outageClass(1.0), 0);
  EXPECT_EQ(io::outageClass(2.0 + 1e-9), 1);
  EXPECT_EQ(io::outageClass(2.5), 2);
  EXPECT_EQ(io::outageClass(8.0), 3);
  EXPECT_EQ(io::outageClass(20.0), 4);
  EXPECT_EQ(io::outageClass(30.0), 5);
}

TEST(SolutionScoring, ReacquisitionsByOutageWhereKnown) {
  // Three reacquisitions after 2 s (two) and 8 s outages, one with no known outage; one
  // injected slip, which stays out of the outage classes.
  const std::vector<io::SlipTruth> truth = {{GpsTime(10, 0), "G05", "L1C", 123456, 1, "reacquisition"},
                                            {GpsTime(10, 0), "G07", "L1C", -98765, 1, "reacquisition"},
                                            {GpsTime(20, 0), "G09", "L2W", 4242, 1, "reacquisition"},
                                            {GpsTime(30, 0), "G11", "L1C", 77, 1, "reacquisition"},
                                            {GpsTime(40, 0), "G13", "L1C", 3, 0, "injected"}};
  std::vector<io::SlipDecision> d(3);
  d[0] = {GpsTime(10, 0), "G05", "L1C", "lli", "repaired", 9, 3, 123456.1, 123456L, ""};  // exact
  d[1] = {GpsTime(10, 0), "G07", "L1C", "lli", "new_arc", 9, 3, 0, {}, ""};                // detected
  d[2] = {GpsTime(20, 0), "G09", "L2W", "lli", "repaired", 9, 3, 4243, 4243L, ""};         // wrong integer
  const io::OutageLookup outage = [](const io::SlipTruth& s) -> std::optional<double> {
    if (s.sat == "G11") return std::nullopt;
    return s.time == GpsTime(10, 0) ? 2.0 : 8.0;
  };
  const auto s = io::scoreSlips(d, truth, 0.5, outage);
  const std::size_t reacquired[6] = {0, 2, 0, 1, 0, 0}, detected[6] = {0, 2, 0, 1, 0, 0}, exact[6] = {0, 1, 0, 0, 0, 0};
  for (int c = 0; c < 6; ++c) {
    SCOPED_TRACE(io::kOutageClasses[c]);
    EXPECT_EQ(s.byOutage[c].reacquired, reacquired[c]);
    EXPECT_EQ(s.byOutage[c].detected, detected[c]);
    EXPECT_EQ(s.byOutage[c].repairedExact, exact[c]);
  }
  EXPECT_EQ(s.injected, 1u);
  EXPECT_EQ(s.missed, 1u);
  // Without a lookup no reacquisition is classed.
  const auto plain = io::scoreSlips(d, truth);
  for (const auto& c : plain.byOutage) EXPECT_EQ(c.reacquired, 0u);
}

// Every GPS L1 carrier lost at once: the repair sets the group's common integer through its
// pivot (note common_shift), one cycle off the truth here; the others are exact in DD when they
// are off by the same cycle. An injected slip is never forgiven a common integer.
TEST(SolutionScoring, ReacquisitionsOfACommonShiftGroupAreExactInDd) {
  const std::vector<io::SlipTruth> truth = {{GpsTime(10, 0), "G05", "L1C", 100, 1, "reacquisition"},
                                            {GpsTime(10, 0), "G07", "L1C", -50, 1, "reacquisition"},
                                            {GpsTime(10, 0), "G09", "L1C", 20, 1, "reacquisition"},
                                            {GpsTime(10, 0), "E11", "L1C", 30, 1, "reacquisition"},
                                            {GpsTime(40, 0), "G13", "L1C", 3, 0, "injected"}};
  std::vector<io::SlipDecision> d(5);
  d[0] = {GpsTime(10, 0), "G05", "L1C", "lli", "repaired", 1, 1, 100.6, 101L, "common_shift"};
  d[1] = {GpsTime(10, 0), "G07", "L1C", "lli", "repaired", 1, 1, -48.4, -49L, ""};  // exact in DD
  d[2] = {GpsTime(10, 0), "G09", "L1C", "lli", "repaired", 1, 1, 20.1, 20L, ""};    // one off in DD
  d[3] = {GpsTime(10, 0), "E11", "L1C", "lli", "repaired", 1, 1, 31.0, 31L, ""};    // another system: no shift
  d[4] = {GpsTime(40, 0), "G13", "L1C", "lli", "repaired", 1, 1, 4.0, 4L, "common_shift"};
  const io::OutageLookup outage = [](const io::SlipTruth&) -> std::optional<double> { return 2.0; };
  const auto s = io::scoreSlips(d, truth, 0.5, outage);
  EXPECT_EQ(s.byOutage[1].reacquired, 4u);
  EXPECT_EQ(s.byOutage[1].repairedExact, 2u);  // G05, G07
  EXPECT_EQ(s.repairedExact, 0u);              // G13 is 4, not 3
}

TEST(SolutionScoring, ReadsSlipsCsvAndRejectsBadStatus) {
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/slips.csv",
                  "gpst,sat,signal,detector,statistic,threshold,float_jump_cycles,repaired_cycles,status\n"
                  "100.0,G05,L1C,robust,25.0,9.0,2.96,3,repaired\n"
                  "101.0,G07,L1C,gf,12.0,9.0,0.4,,new_arc\n");
  const auto d = io::readSlipsCsv(dir + "/slips.csv");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(*d[0].repairedCycles, 3);
  EXPECT_FALSE(d[1].repairedCycles);
  EXPECT_EQ(d[0].note, "");  // no note column: DESIGN.md's columns alone
  test::writeFile(dir + "/noted.csv",
                  "gpst,sat,signal,detector,statistic,threshold,float_jump_cycles,repaired_cycles,status,jump_sigma_cycles,note\n"
                  "100.0,G05,L1C,lli,1,1,2.96,3,repaired,0.01,common_shift\n");
  EXPECT_EQ(io::readSlipsCsv(dir + "/noted.csv").at(0).note, "common_shift");
  test::writeFile(dir + "/bad.csv",
                  "gpst,sat,signal,detector,statistic,threshold,float_jump_cycles,repaired_cycles,status\n"
                  "100.0,G05,L1C,robust,25.0,9.0,2.96,,repaired\n");
  EXPECT_THROW(io::readSlipsCsv(dir + "/bad.csv"), Error);
}

// Every alarm where nothing slipped is a false one, whatever became of it, counted by status.
TEST(SolutionScoring, FalseAlarmsCountRejectedAndNewArcsApart) {
  const std::vector<io::SlipTruth> truth = {{GpsTime(10, 0), "G05", "L1C", 3, 0, "injected"}};
  std::vector<io::SlipDecision> d(4);
  d[0] = {GpsTime(10, 0), "G05", "L1C", "robust", "repaired", 9, 3, 3.1, 3L, ""};  // the slip
  d[1] = {GpsTime(10, 0), "G05", "L2W", "gf", "rejected", 9, 3, 0.02, {}, ""};      // its other band: cleared
  d[2] = {GpsTime(30, 0), "G07", "L1C", "robust", "new_arc", 9, 3, 0.4, {}, ""};    // an arc broken for nothing
  d[3] = {GpsTime(40, 0), "G09", "L1C", "robust", "repaired", 9, 3, 1.0, 1L, ""};   // a slip put into clean data
  const auto s = io::scoreSlips(d, truth);
  EXPECT_EQ(s.repairedExact, 1u);
  EXPECT_EQ(s.falseAlarms, 3u);
  EXPECT_EQ(s.falseRejected, 1u);
  EXPECT_EQ(s.falseNewArcs, 1u);
  EXPECT_EQ(s.falseRepairs, 1u);
}

// A common-shift group is scored by the offset most of its repairs share: one member that
// differs from the others is not exact, even when its own offset would make it so.
TEST(SolutionScoring, CommonShiftIsTheOffsetMostMembersShare) {
  const std::vector<io::SlipTruth> truth = {{GpsTime(10, 0), "G05", "L1C", 100, 1, "reacquisition"},
                                            {GpsTime(10, 0), "G07", "L1C", -50, 1, "reacquisition"},
                                            {GpsTime(10, 0), "G09", "L1C", 20, 1, "reacquisition"}};
  std::vector<io::SlipDecision> d(3);
  d[0] = {GpsTime(10, 0), "G05", "L1C", "lli", "repaired", 1, 1, 102.1, 102L, "common_shift"};  // +2
  d[1] = {GpsTime(10, 0), "G07", "L1C", "lli", "repaired", 1, 1, -48.0, -48L, "common_shift"};  // +2
  d[2] = {GpsTime(10, 0), "G09", "L1C", "lli", "repaired", 1, 1, 25.0, 25L, "common_shift"};    // +5: wrong in DD
  const io::OutageLookup outage = [](const io::SlipTruth&) -> std::optional<double> { return 2.0; };
  const auto s = io::scoreSlips(d, truth, 0.5, outage);
  EXPECT_EQ(s.byOutage[1].reacquired, 3u);
  EXPECT_EQ(s.byOutage[1].repairedExact, 2u);
}
