// `slipguard evaluate` end to end: the binary reads a .pos and truth and prints the JSON scores.
#include "slipguard/core/frames.h"
#include "slipguard/io/pos_file.h"
#include "slipguard/io/truth_file.h"
#include "test_support.h"

#include <array>
#include <cstdio>
#include <regex>

using namespace slipguard;

using test::jsonNumber;

TEST(EvaluateCommand, ScoresAKnownOffsetAgainstTruthCsv) {
  const std::string dir = test::scratchDir();
  const Eigen::Vector3d origin = geodeticToEcef({0.61, 2.39, 80.0});
  // Truth: a point moving north at 1 m/s, sampled at 10 Hz.
  std::string truth = "gpst,x,y,z,vx,vy,vz,qw,qx,qy,qz\n";
  for (int i = 0; i <= 100; ++i) {
    const Eigen::Vector3d p = enuToEcef({0.0, 0.1 * i, 0.0}, origin);
    char row[256];
    std::snprintf(row, sizeof row, "%d.%d,%.4f,%.4f,%.4f,0,0,0,1,0,0,0\n", 1000 + i / 10, i % 10, p.x(), p.y(), p.z());
    truth += row;
  }
  test::writeFile(dir + "/truth.csv", truth);
  // Solution at 1 Hz: fixed epochs 2 cm east of the truth, the last one a float 0.5 m up.
  std::vector<io::PosRecord> records;
  for (int s = 0; s <= 10; ++s) {
    io::PosRecord r;
    r.time = GpsTime(1000 + s, 0.0);
    r.ecef = enuToEcef({0.02, 1.0 * s, s == 10 ? 0.5 : 0.0}, origin);
    r.quality = s == 10 ? 2 : 1;
    records.push_back(r);
  }
  io::writePosFile(dir + "/sol.pos", records, io::PosFormat::LatLonHeight, {"test"});
  std::string out;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " evaluate --solution " + dir + "/sol.pos --truth " + dir +
                                 "/truth.csv",
                             &out),
            0)
      << out;
  EXPECT_EQ(jsonNumber(out, "epochs"), 11);
  EXPECT_NEAR(jsonNumber(out, "fix_rate"), 10.0 / 11.0, 1e-4);
  EXPECT_NEAR(jsonNumber(out, "h_rms_m"), 0.02, 2e-4);
  EXPECT_NEAR(jsonNumber(out, "v_rms_m"), std::sqrt(0.25 / 11.0), 2e-4);
  EXPECT_EQ(jsonNumber(out, "wrong_fix_rate"), 0.0);
}

TEST(EvaluateCommand, UpstreamRtkSolutionOfNagoyaIsMillimetric) {
  SLIPGUARD_REQUIRE_SHARED(pos, "nagoya_static/rover_rtk.pos");
  // rover_position.txt: 35.13469901 136.97757549 104.8626 (surveyed).
  std::string out;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " evaluate --solution " + pos +
                                 " --truth-llh 35.13469901 136.97757549 104.8626",
                             &out),
            0)
      << out;
  EXPECT_EQ(jsonNumber(out, "epochs"), 301);
  EXPECT_EQ(jsonNumber(out, "fix_rate"), 1.0);  // SOURCE.txt: RTKLIB fixes 100 %
  EXPECT_LT(jsonNumber(out, "h_rms_m"), 0.005);
  EXPECT_LT(jsonNumber(out, "v_rms_m"), 0.01);
}

TEST(EvaluateCommand, BadInputGivesAClearError) {
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/empty.pos", "");
  std::string out;
  EXPECT_NE(test::runCommand(test::slipguardBinary() + " evaluate --solution " + dir + "/empty.pos --truth-llh 1 2 3", &out), 0);
  EXPECT_NE(out.find("empty.pos"), std::string::npos) << out;
  EXPECT_NE(test::runCommand(test::slipguardBinary() + " evaluate --solution " + dir + "/empty.pos", &out), 0);
  EXPECT_NE(out.find("--truth"), std::string::npos) << out;
}

TEST(EvaluateCommand, SlipScoresBySizeAndReacquisitionsByOutage) {
  SLIPGUARD_REQUIRE_SHARED(pos, "nagoya_static/rover_rtk.pos");
  SLIPGUARD_REQUIRE_SHARED(sim, "sim_drive_a");
  // The slip scores do not depend on the solution: nagoya's RTKLIB solution stands in for one.
  // The truth: sim_drive_a's (injected slips, and reacquisitions after its 2 s "bridge", its 8 s
  // "tunnel" and the 50 s of low satellites in its "urban" sector, SOURCE.txt);
  // the decisions: every reacquisition repaired exactly, and the injected slips left alone.
  const auto truth = io::readSlipsTruthCsv(sim + "/slips_truth.csv");
  std::size_t reacquisitions = 0, injected = 0;
  std::string slips = "gpst,sat,signal,detector,statistic,threshold,float_jump_cycles,repaired_cycles,status\n";
  for (const auto& s : truth) {
    if (s.kind == "injected") {
      ++injected;
      continue;
    }
    ++reacquisitions;
    slips += s.time.toString(3) + "," + s.sat + "," + s.signal + ",lli,1,1," + std::to_string(s.cycles) + "," +
             std::to_string(s.cycles) + ",repaired\n";
  }
  ASSERT_GT(reacquisitions, 0u);
  const std::string dir = test::scratchDir();
  test::writeFile(dir + "/slips.csv", slips);
  std::string out;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " evaluate --solution " + pos +
                                 " --truth-llh 35.13469901 136.97757549 104.8626 --slips " + dir +
                                 "/slips.csv --slips-truth " + sim + "/slips_truth.csv --rover " + sim + "/rover.obs",
                             &out),
            0)
      << out;
  EXPECT_EQ(jsonNumber(out, "injected"), static_cast<double>(injected));
  EXPECT_EQ(jsonNumber(out, "detected"), 0);
  EXPECT_EQ(jsonNumber(out, "false_alarms"), 0);
  // by_size: the classes add up to the injected slips, none detected.
  double sizes = 0.0;
  for (const char* c : {"1", "2", "3-5", ">5"}) {
    const std::regex re("\"" + std::string(c) + "\": \\{\"injected\": ([0-9]+), \"detected\": 0, \"repaired_exact\": 0\\}");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(out, m, re)) << c << " in " << out;
    sizes += std::stod(m[1]);
  }
  EXPECT_EQ(sizes, static_cast<double>(injected));
  // by_outage: every reacquisition lands in the 2 s, 8 s or 50 s class, repaired exactly.
  auto outageClass = [&](const char* c) {
    const std::regex re("\"" + std::string(c) + "\": \\{\"reacquired\": ([0-9]+), \"detected\": ([0-9]+), "
                        "\"repaired_exact\": ([0-9]+)\\}");
    std::smatch m;
    if (!std::regex_search(out, m, re)) {
      ADD_FAILURE() << c << " not in " << out;
      return std::array<double, 3>{};
    }
    return std::array<double, 3>{std::stod(m[1]), std::stod(m[2]), std::stod(m[3])};
  };
  double classed = 0.0;
  for (const char* c : {"<=2", "<=10", ">20"}) {
    const auto r = outageClass(c);
    EXPECT_GT(r[0], 0) << c;
    EXPECT_EQ(r[1], r[0]) << c;
    EXPECT_EQ(r[2], r[0]) << c;
    classed += r[0];
  }
  EXPECT_EQ(classed, static_cast<double>(reacquisitions));
  for (const char* other : {"<=1", "<=5", "<=20"}) EXPECT_EQ(outageClass(other)[0], 0) << other;
  // Without --rover there is no outage breakdown.
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " evaluate --solution " + pos +
                                 " --truth-llh 35.13469901 136.97757549 104.8626 --slips " + dir +
                                 "/slips.csv --slips-truth " + sim + "/slips_truth.csv",
                             &out),
            0)
      << out;
  EXPECT_EQ(out.find("by_outage"), std::string::npos) << out;
  EXPECT_NE(out.find("by_size"), std::string::npos) << out;
}
