// IMU log, cluster description, calibration and noise-model readers/writers; bad input.
#include "slipguard/core/error.h"
#include "slipguard/imu/board_samples.h"
#include "slipguard/imu/calibration.h"
#include "slipguard/imu/cluster_description.h"
#include "slipguard/imu/imu_log.h"
#include "slipguard/imu/noise_model.h"
#include "test_support.h"

#include <cmath>

namespace slipguard::imu {
namespace {
using test::scratchDir;
using test::writeFile;

WarningLog quietWarnings() {
  WarningLog w;
  w.setSink(nullptr);
  return w;
}

TEST(ImuLog, ReadsRowsKeepingMicroseconds) {
  const std::string path = scratchDir() + "/imu.csv";
  writeFile(path, "# comment\ngpst,imu,gx,gy,gz,ax,ay,az\n1403252700.000045,2,-45,-90,39,-689,-549,8247\n"
                  "1403252700.010046,2,1,2,3,4,5,6\n");
  WarningLog w = quietWarnings();
  const ImuLog log = readImuLog(path, w);
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.samples[0].imu, 2);
  EXPECT_EQ(log.samples[0].time.wholeSeconds(), 1403252700);
  EXPECT_NEAR(log.samples[0].time.fraction(), 45e-6, 1e-12);
  EXPECT_NEAR(log.samples[1].time - log.samples[0].time, 0.010001, 1e-12);
  EXPECT_EQ(log.samples[0].accel.z(), 8247);
  EXPECT_EQ(log.samples[1].line, 4);
  EXPECT_EQ(w.total(), 0u);
}

TEST(ImuLog, WriteThenReadIsExact) {
  const std::string path = scratchDir() + "/out.csv";
  std::vector<ImuSample> in(3);
  for (int i = 0; i < 3; ++i) {
    in[i].time = GpsTime(1403252700, 0.000123 + 0.01 * i);
    in[i].imu = i % 2;
    in[i].gyro = {0.1234567891 * i, -2.5e-5, 3};
    in[i].accel = {9.80665, -0.001, 1e-7};
  }
  writeImuLog(path, in, {"test"});
  WarningLog w = quietWarnings();
  const ImuLog out = readImuLog(path, w);
  ASSERT_EQ(out.samples.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out.samples[i].time - in[i].time, 0.0, 1e-9);
    EXPECT_NEAR((out.samples[i].gyro - in[i].gyro).norm(), 0.0, 1e-9);
    EXPECT_NEAR((out.samples[i].accel - in[i].accel).norm(), 0.0, 1e-9);
  }
}

TEST(ImuLog, NanBackwardsAndDuplicateRowsAreCountedAndSkipped) {
  const std::string path = scratchDir() + "/bad.csv";
  writeFile(path,
            "gpst,imu,gx,gy,gz,ax,ay,az\n"
            "100.00,0,1,1,1,1,1,1\n"
            "100.00,1,1,1,1,1,1,1\n"
            "100.01,0,nan,1,1,1,1,1\n"   // line 4: NaN
            "100.01,0,1,1,1,1,1,1\n"
            "100.01,0,1,1,1,1,1,1\n"     // line 6: duplicate
            "100.005,0,1,1,1,1,1,1\n"    // line 7: backwards for IMU 0
            "100.02,1,1,1,1,1,inf,1\n"   // line 8: inf
            "100.02,0,1,1,1,1,1,1\n");
  WarningLog w = quietWarnings();
  const ImuLog log = readImuLog(path, w);
  EXPECT_EQ(log.samples.size(), 4u);
  EXPECT_EQ(w.count(kWarnNonFinite), 2u);
  EXPECT_EQ(w.count(kWarnDuplicateRow), 1u);
  EXPECT_EQ(w.count(kWarnTimeBackwards), 1u);
}

TEST(ImuLog, GarbageIsAnErrorWithFileAndLine) {
  const std::string path = scratchDir() + "/garbage.csv";
  writeFile(path, "gpst,imu,gx,gy,gz,ax,ay,az\n100.00,0,1,1,1,1,1,1\n100.01,0,1,abc,1,1,1,1\n");
  WarningLog w = quietWarnings();
  try {
    readImuLog(path, w);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("gy"), std::string::npos);
  }
  writeFile(path, "gpst,imu,gx,gy,gz,ax,ay\n100.00,0,1,1,1,1,1\n");
  EXPECT_THROW(readImuLog(path, w), Error);  // missing column az
  writeFile(path, "gpst,imu,gx,gy,gz,ax,ay,az\n1e2x,0,1,1,1,1,1,1\n");
  EXPECT_THROW(readImuLog(path, w), Error);
}

// A logger cut off while writing its last row: the streaming reader (the window's) skips it with
// a counted warning; the batch's reader and a short row anywhere else are errors with the line.
TEST(ImuLog, TruncatedLastRowIsAWarningWhileStreamingAndAnErrorOtherwise) {
  const std::string path = scratchDir() + "/cut.csv";
  writeFile(path, "gpst,imu,gx,gy,gz,ax,ay,az\n100.00,0,1,1,1,1,1,1\n100.01,0,1,1,1,1,1,1\n100.02,0,1,1\n\n# end\n");
  WarningLog w = quietWarnings();
  ImuLogReader reader(path, w, true);
  ImuSample s;
  int rows = 0;
  while (reader.next(s)) ++rows;
  EXPECT_EQ(rows, 2);
  EXPECT_EQ(w.count(kWarnTruncatedLastRow), 1u);
  try {
    readImuLog(path, w);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 4);
  }
  writeFile(path, "gpst,imu,gx,gy,gz,ax,ay,az\n100.00,0,1,1,1,1,1,1\n100.01,0,1,1\n100.02,0,1,1,1,1,1,1\n");
  ImuLogReader middle(path, w, true);
  EXPECT_TRUE(middle.next(s));
  EXPECT_THROW(middle.next(s), Error);
}

TEST(ClusterDescription, RoundTripAndCalibration) {
  const std::string dir = scratchDir();
  ImuCalibration cal;
  cal.gyroBias = {0.01, -0.02, 0.03};
  cal.accelBias = {0.1, 0.2, -0.3};
  cal.accelM(0, 1) = 0.001;
  writeImuCalibration(dir + "/calib_imu0.yaml", cal);
  ClusterDescription c;
  ImuDescription d;
  d.id = 0;
  d.model = "MPU6050";
  d.positionM = {0.005, -0.005, 0};
  d.rBoardSensor << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  d.units = ImuUnits::Counts;
  d.gyroLsbPerDps = 65.5;
  d.accelLsbPerG = 8192;
  d.calibrationFile = "calib_imu0.yaml";
  c.imus.push_back(d);
  c.rateHz = 100;
  writeClusterDescription(dir + "/cluster.yaml", c);
  const ClusterDescription r = readClusterDescription(dir + "/cluster.yaml");
  ASSERT_EQ(r.imus.size(), 1u);
  EXPECT_TRUE(r.imus[0].rBoardSensor.isApprox(d.rBoardSensor));
  ASSERT_TRUE(r.imus[0].calibration.has_value());
  EXPECT_NEAR(r.imus[0].calibration->accelM(0, 1), 0.001, 1e-15);
  EXPECT_EQ(r.imus[0].units, ImuUnits::Counts);

  // corrected = R * M (si - b): check one value by hand.
  ImuSample s;
  s.gyro = {65.5, 0, 0};   // 1 deg/s on sensor x
  s.accel = {0, 0, 8192};  // 1 g on sensor z
  WarningLog w = quietWarnings();
  const auto b = toBoardFrame(r.imus[0], {s}, w);
  const Eigen::Vector3d gSensor = Eigen::Vector3d(M_PI / 180.0, 0, 0) - cal.gyroBias;
  EXPECT_NEAR((b[0].gyro - d.rBoardSensor * gSensor).norm(), 0.0, 1e-12);
  const Eigen::Vector3d aSensor = cal.accelM * (Eigen::Vector3d(0, 0, 9.80665) - cal.accelBias);
  EXPECT_NEAR((b[0].accel - d.rBoardSensor * aSensor).norm(), 0.0, 1e-12);
  EXPECT_FALSE(b[0].saturated);
}

TEST(ClusterDescription, BadInputNamesFileAndLine) {
  const std::string dir = scratchDir();
  writeFile(dir + "/c.yaml", "imus:\n  - id: 0\n    position_m: [0, 0]\n");
  EXPECT_THROW(readClusterDescription(dir + "/c.yaml"), Error);
  writeFile(dir + "/c.yaml", "imus:\n  - id: 0\n    position_m: [0, 0, 0]\n    R_board_sensor: [[1,0,0],[0,1,0],[0,0,2]]\n");
  try {
    readClusterDescription(dir + "/c.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 4);
  }
  writeFile(dir + "/c.yaml", "imus:\n  - id: 0\n    position_m: [0, 0, 0]\n    calibration: missing.yaml\n");
  EXPECT_THROW(readClusterDescription(dir + "/c.yaml"), Error);
  writeFile(dir + "/c.yaml", "imus:\n  - id: 0\n    position_m: [0, 0, 0]\n    units: volts\n");
  EXPECT_THROW(readClusterDescription(dir + "/c.yaml"), Error);
}

TEST(BoardSamples, SaturationIsFlaggedAndCounted) {
  ImuDescription d;
  d.units = ImuUnits::Counts;
  d.gyroLsbPerDps = 65.5;
  d.accelLsbPerG = 8192;
  ImuSample ok, sat;
  ok.accel = {0, 0, 8192};
  sat.gyro = {32767, 0, 0};
  WarningLog w = quietWarnings();
  const auto b = toBoardFrame(d, {ok, sat}, w);
  EXPECT_FALSE(b[0].saturated);
  EXPECT_TRUE(b[1].saturated);
  EXPECT_EQ(w.count(kWarnSaturated), 1u);
}

TEST(ClusterDescription, ReadsSimDriveA) {
  SLIPGUARD_REQUIRE_SHARED(path, "sim_drive_a/cluster.yaml");
  const ClusterDescription c = readClusterDescription(path);
  ASSERT_EQ(c.imus.size(), 4u);
  EXPECT_DOUBLE_EQ(c.rateHz, 100.0);
  EXPECT_NEAR(c.imus[1].positionM.x(), -0.005, 1e-12);
  ASSERT_TRUE(c.imus[3].calibration.has_value());
  EXPECT_NEAR(c.leverArmAntennaM.z(), 0.1, 1e-12);
}

TEST(NoiseModel, RoundTrip) {
  const std::string path = scratchDir() + "/noise.yaml";
  ImuNoiseModel m;
  m.imusFused = {0, 1, 3};
  m.positionM = {0.001, 0, 0};
  m.gyroWhite = {1e-4, 2e-4, 3e-4};
  m.accelWhite = {1e-3, 2e-3, 3e-3};
  m.gyroBiasInstability = {1e-5, 1e-5, 2e-5};
  m.accelBiasInstability = {1e-4, 1e-4, 2e-4};
  m.gyroBiasRandomWalk = {1e-6, 1e-6, 2e-6};
  m.accelBiasRandomWalk = {1e-5, 1e-5, 2e-5};
  m.biasRandomWalkSource = "bias_instability";
  m.windowStartS = 0;
  m.windowEndS = 60;
  writeImuNoiseModel(path, m);
  const ImuNoiseModel r = readImuNoiseModel(path);
  EXPECT_EQ(r.imusFused, m.imusFused);
  EXPECT_TRUE(r.gyroWhite.isApprox(m.gyroWhite, 1e-7));
  EXPECT_TRUE(r.accelBiasRandomWalk.isApprox(m.accelBiasRandomWalk, 1e-7));
  EXPECT_EQ(r.biasRandomWalkSource, "bias_instability");
  EXPECT_DOUBLE_EQ(r.windowEndS, 60.0);
}

}  // namespace
}  // namespace slipguard::imu
