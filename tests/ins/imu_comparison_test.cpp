#include "compare_imus_table.h"
#include "test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/ins/imu_comparison.h"
#include "slipguard/ins/reference_imus.h"
#include "slipguard/io/csv.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace slipguard::ins {
namespace {

std::vector<ImuOption> draftOptions() {
  return {{"single", "1 x MPU6050", "draft", "", draftSingleMpu6050()},
          {"cluster", "cluster", "draft", "", draftMpu6050Cluster()},
          {"midgrade", "ADIS16465", "datasheet", "", adis16465Datasheet()}};
}

TEST(ReferenceImus, DraftTablesAndDatasheetInSi) {
  const imu::ImuNoiseModel c = draftMpu6050Cluster();
  EXPECT_NEAR(c.gyroWhite.x(), 0.1044 * constants::kDegToRad / 60.0, 1e-12);   // Table 6
  EXPECT_NEAR(c.accelBiasInstability.z(), 0.0472e-3 * 9.80665, 1e-12);        // Table 3
  const imu::ImuNoiseModel s = draftSingleMpu6050();
  EXPECT_NEAR(s.gyroBiasInstability.y(), (3.272 + 3.215 + 4.370 + 5.087) / 4.0 * constants::kDegToRad / 3600.0, 1e-12);
  // The draft's claim: the cluster has about half the noise of one MPU6050 (sqrt(4)).
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(s.gyroWhite[a] / c.gyroWhite[a], 2.0, 0.2);
  const imu::ImuNoiseModel m = adis16465Datasheet();
  EXPECT_NEAR(m.accelWhite.x(), 0.012 / 60.0, 1e-12);
}

TEST(ReferenceImus, AllanParamsFileAndItsErrors) {
  const std::string dir = test::scratchDir();
  const std::string header = "imu,sensor,axis,white_si,bias_instability_si,bi_tau_s,rrw_si,arw_deg_rt_h,bi_deg_h\n";
  std::string text = header;
  for (const char* sensor : {"gyro", "accel"})
    for (const char* axis : {"x", "y", "z"})
      text += std::string("cluster,") + sensor + "," + axis + ",1e-5,2e-6,30,,0.03,0.4\n";
  test::writeFile(dir + "/allan_params.csv", text);
  const imu::ImuNoiseModel m = noiseFromAllanParams(dir + "/allan_params.csv", "cluster");
  EXPECT_DOUBLE_EQ(m.gyroWhite.z(), 1e-5);
  EXPECT_DOUBLE_EQ(m.accelBiasInstabilityTau.y(), 30.0);
  EXPECT_DOUBLE_EQ(m.gyroBiasRandomWalk.x(), 0.0);
  try {
    noiseFromAllanParams(dir + "/allan_params.csv", "3");
    FAIL() << "missing IMU accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("imu '3'"), std::string::npos) << e.what();
  }
  test::writeFile(dir + "/bad.csv", header + "cluster,gyro,x,abc,2e-6,30,,0.03,0.4\n");
  try {
    noiseFromAllanParams(dir + "/bad.csv", "cluster");
    FAIL() << "bad number accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
  }
}

TEST(ImuComparison, ClusterBeatsSingleAndResultsAreConsistent) {
  GapAnalysisOptions gap;
  gap.latitude = 55.75 * constants::kDegToRad;
  const std::vector<ImuComparisonRow> rows = compareImus(draftOptions(), gap);
  ASSERT_EQ(rows.size(), 3u);
  const ImuComparisonRow &single = rows[0], &cluster = rows[1];
  for (std::size_t i = 0; i < kComparisonTimesS.size(); ++i) {
    EXPECT_LT(cluster.horizontalSigmaM[i], single.horizontalSigmaM[i]);
    if (i > 0) {
      EXPECT_GT(single.horizontalSigmaM[i], single.horizontalSigmaM[i - 1]);
    }
  }
  for (const ImuComparisonRow& r : rows) {
    EXPECT_GT(r.gapWideLaneS, r.gapL1S);          // a longer wavelength tolerates more drift
    EXPECT_GT(r.slipL1After10s, r.slipL1After1s);
  }
  EXPECT_GT(cluster.gapL1S, single.gapL1S);
}

// README's compare-imus table on the draft's figures (latitude 55.75 deg, the command's
// defaults), every result column. The computation is deterministic: the README's rounding
// (half a unit of its last digit) plus 1 % is the margin.
TEST(ImuComparison, ReadmeTableOnTheDraftFigures) {
  const TableRow readme[] = {
      {"1 x MPU6050", {0.0019, 0.025, 0.097, 1.56}, 2.8, 7.4, 0.15, 2.28, 0.17, 0.53},
      {"4 x MPU6050 cluster", {0.0009, 0.013, 0.050, 0.80}, 4.2, 10.8, 0.13, 1.25, 0.17, 0.32},
      {"ADIS16465-1", {0.0002, 0.008, 0.049, 0.90}, 6.2, 11.2, 0.13, 1.07, 0.17, 0.29},
  };
  GapAnalysisOptions gap;
  gap.latitude = 55.75 * constants::kDegToRad;
  const std::vector<ImuComparisonRow> rows = compareImus(draftOptions(), gap);
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t r = 0; r < 3; ++r) {
    const ImuComparisonRow& m = rows[r];
    expectTableRow(readme[r], m.horizontalSigmaM, m.gapL1S, m.gapWideLaneS,
                   {m.slipL1After1s, m.slipL1After10s, m.slipWlAfter1s, m.slipWlAfter10s});
  }
}

// README's second table: compare-imus with the noise models that `slipguard fuse --noise`
// measures on the static first minute of sim_drive_a (all four IMUs, and IMU 0 alone), noise
// columns included. (Its third row, the real MPU6050 recording, needs the Python converter and
// is not asserted here.)
TEST(ImuComparison, ReadmeTableOnSimDriveAMeasuredNoise) {
  if (!std::filesystem::exists(test::slipguardBinary())) GTEST_SKIP() << "slipguard binary not built";
  SLIPGUARD_REQUIRE_SHARED(data, "sim_drive_a");
  const std::string dir = test::scratchDir(), bin = test::slipguardBinary();
  const std::string fuse = bin + " fuse " + data + "/imu.csv --cluster " + data + "/cluster.yaml";
  std::string out;
  ASSERT_EQ(test::runCommand(fuse + " -o " + dir + "/f4.csv --noise " + dir + "/cluster.yaml", &out), 0) << out;
  ASSERT_EQ(test::runCommand(fuse + " --imus 0 -o " + dir + "/f1.csv --noise " + dir + "/single.yaml", &out), 0) << out;
  ASSERT_EQ(test::runCommand(bin + " compare-imus --single-noise " + dir + "/single.yaml --cluster-noise " + dir +
                                 "/cluster.yaml --no-plots -o " + dir + "/compare",
                             &out),
            0)
      << out;
  const TableRow readme[] = {
      {"1 x MPU6050 (IMU 0)", {0.0022, 0.041, 0.193, 4.13}, 2.5, 5.7, 0.15, 4.31, 0.17, 0.96},
      {"4 x MPU6050 cluster", {0.0012, 0.023, 0.103, 1.92}, 3.4, 7.6, 0.14, 2.41, 0.17, 0.56},
  };
  const TableNoise readmeNoise[] = {{0.195, 7.92, 0.2741, 0.1761}, {0.106, 3.84, 0.1489, 0.1031}};
  io::CsvReader csv(dir + "/compare/compare_imus.csv");
  for (int r = 0; r < 2; ++r) expectCsvRow(csv, readmeNoise[r], readme[r]);
}

TEST(ImuComparison, CommandWritesTableCsvAndGrowth) {
  if (!std::filesystem::exists(test::slipguardBinary())) GTEST_SKIP() << "slipguard binary not built";
  const std::string dir = test::scratchDir();
  std::string out;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " compare-imus --lat 45 --duration 60 --no-plots -o " + dir, &out), 0)
      << out;
  io::CsvReader csv(dir + "/compare_imus.csv");
  std::vector<std::string> f;
  int rows = 0;
  while (csv.next(f)) {
    ++rows;
    EXPECT_GT(csv.number(f, csv.column("gap_l1_s")), 0.0);
  }
  EXPECT_EQ(rows, 3);
  EXPECT_NE(test::readFile(dir + "/compare_imus.md").find("| 4 x MPU6050 cluster |"), std::string::npos);
  io::CsvReader growth(dir + "/error_growth.csv");
  EXPECT_TRUE(growth.findColumn("cluster_dd_m"));
  // A broken noise file is refused with its name and nothing is written.
  const std::string bad = dir + "/bad";
  test::writeFile(dir + "/noise.yaml", "position_m: [0, 0]\n");
  EXPECT_NE(test::runCommand(test::slipguardBinary() + " compare-imus --cluster-noise " + dir + "/noise.yaml -o " + bad, &out), 0);
  EXPECT_NE(out.find("noise.yaml"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(bad + "/compare_imus.csv"));
}

}  // namespace
}  // namespace slipguard::ins
