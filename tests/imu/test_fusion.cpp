// ClusterFusion on sim_drive_a: noise halves with four IMUs, injected faults are detected and
// excluded, a rotated IMU fuses like the others; and on small synthetic logs: lever arms cancel,
// N = 1 and a missing IMU work.
#include "slipguard/core/error.h"
#include "slipguard/imu/allan_deviation.h"
#include "slipguard/imu/allan_parameters.h"
#include "slipguard/imu/cluster_fusion.h"
#include "test_support.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

namespace slipguard::imu {
namespace {
namespace fs = std::filesystem;

WarningLog quiet() {
  WarningLog w;
  w.setSink(nullptr);
  return w;
}

std::vector<double> axisSeries(const std::vector<Eigen::Vector3d>& v, int axis, std::size_t from, std::size_t to) {
  std::vector<double> out;
  for (std::size_t k = from; k < to && k < v.size(); ++k) out.push_back(v[k][axis]);
  return out;
}

double whiteOf(const std::vector<double>& y, double dt) {
  return extractAllanParameters(overlappingAllanDeviation(y, dt), static_cast<long>(y.size())).white;
}

FusionResult fuseFiles(const std::string& log, const std::string& cluster, WarningLog& w, FusionOptions o = {}) {
  const ClusterDescription c = readClusterDescription(cluster);
  return ClusterFusion(c, o).fuseLog(readImuLog(log, w), w);
}

// Copies sim_drive_a's cluster.yaml and calibrations into `dir`, and imu.csv with `edit` applied
// to every data row (fields: gpst, imu, gx, gy, gz, ax, ay, az as text).
void copySimWithEdit(const std::string& simDir, const std::string& dir,
                     const std::function<void(std::vector<std::string>&, double)>& edit) {
  for (const char* f : {"cluster.yaml", "calib_imu0.yaml", "calib_imu1.yaml", "calib_imu2.yaml", "calib_imu3.yaml"})
    fs::copy_file(simDir + "/" + f, dir + "/" + f, fs::copy_options::overwrite_existing);
  std::ifstream in(simDir + "/imu.csv");
  std::ofstream out(dir + "/imu.csv");
  std::string line;
  double t0 = -1;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("gpst", 0) == 0) {
      out << line << '\n';
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) f.push_back(field);
    const double t = std::stod(f[0]);
    if (t0 < 0) t0 = t;
    edit(f, t - t0);
    for (std::size_t i = 0; i < f.size(); ++i) out << (i ? "," : "") << f[i];
    out << '\n';
  }
}

// Per-sample sigma of the healthy fused output, per axis: its white noise from the Allan
// deviation over the static first minute, N / sqrt(dt), read as measured (the noise model takes
// the IMUs' sub-millisecond interpolation out and states 1.5-3 % more on sim_drive_a).
Eigen::Vector3d fusedSigma(const FusionResult& r, bool gyro) {
  Eigen::Vector3d s;
  for (int axis = 0; axis < 3; ++axis) s[axis] = whiteOf(axisSeries(gyro ? r.gyro : r.accel, axis, 0, 6000), 0.01) / 0.1;
  return s;
}
Eigen::Vector3d fusedGyroSigma(const FusionResult& r) { return fusedSigma(r, true); }
Eigen::Vector3d fusedAccelSigma(const FusionResult& r) { return fusedSigma(r, false); }

// Largest |faulty - healthy| / sigma over all valid epochs, gyro and accel axes.
double worstDeviation(const FusionResult& healthy, const FusionResult& faulty) {
  const Eigen::Vector3d sg = fusedGyroSigma(healthy), sa = fusedAccelSigma(healthy);
  double worst = 0;
  EXPECT_EQ(healthy.epochs.size(), faulty.epochs.size());
  for (std::size_t k = 0; k < healthy.epochs.size() && k < faulty.epochs.size(); ++k) {
    if (!healthy.valid[k] || !faulty.valid[k]) continue;
    const double g = ((faulty.gyro[k] - healthy.gyro[k]).cwiseAbs().cwiseQuotient(sg)).maxCoeff();
    const double a = ((faulty.accel[k] - healthy.accel[k]).cwiseAbs().cwiseQuotient(sa)).maxCoeff();
    worst = std::max({worst, g, a});
  }
  return worst;
}

class SimDriveFusion : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string dir = test::sharedData("sim_drive_a");
    if (dir.empty()) return;
    WarningLog w = quiet();
    healthy_ = new FusionResult(fuseFiles(dir + "/imu.csv", dir + "/cluster.yaml", w));
  }
  static void TearDownTestSuite() {
    delete healthy_;
    healthy_ = nullptr;
  }
  static FusionResult* healthy_;
};
FusionResult* SimDriveFusion::healthy_ = nullptr;

TEST_F(SimDriveFusion, StaticMinuteNoiseIsAboutHalf) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a/imu.csv");
  const FusionResult& r = *healthy_;
  EXPECT_EQ(r.imuIds.size(), 4u);
  EXPECT_LT(r.positionM.norm(), 1e-3);  // near the board centre
  EXPECT_TRUE(r.faults.empty()) << r.faults.size() << " faults on healthy data, first IMU " << r.faults.front().imu;
  const double dt = 0.01;
  const std::size_t end = 6000;  // the static first minute
  for (int sensor = 0; sensor < 2; ++sensor) {
    for (int axis = 0; axis < 3; ++axis) {
      const auto& fused = sensor == 0 ? r.gyro : r.accel;
      const double wf = whiteOf(axisSeries(fused, axis, 0, end), dt);
      double single = 0;
      for (int id : r.imuIds) {
        const auto& s = sensor == 0 ? r.perImu.at(id).gyro : r.perImu.at(id).accel;
        single += whiteOf(axisSeries(s, axis, 0, end), dt) / 4.0;
      }
      const double ratio = wf / single;
      std::printf("sim_drive_a static minute %s %c: single %.4g fused %.4g ratio %.3f\n", sensor ? "accel" : "gyro",
                  "xyz"[axis], single, wf, ratio);
      EXPECT_GT(ratio, 0.45);
      EXPECT_LT(ratio, 0.62);
    }
  }
}

TEST_F(SimDriveFusion, StuckImuIsDetectedAndExcluded) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string scratch = test::scratchDir();
  // IMU 2 frozen for 10 s while driving (95-105 s after the start: into a 90 deg turn).
  std::vector<std::string> frozen;
  copySimWithEdit(dir, scratch, [&](std::vector<std::string>& f, double t) {
    if (f[1] != "2" || t < 95.0 || t >= 105.0) return;
    if (frozen.empty()) frozen = f;
    for (int i = 2; i < 8; ++i) f[i] = frozen[i];
  });
  WarningLog w = quiet();
  const FusionResult r = fuseFiles(scratch + "/imu.csv", scratch + "/cluster.yaml", w);
  const std::size_t onset = 9500, last = 10499;
  bool covered = false;
  for (const FaultInterval& f : r.faults) {
    EXPECT_EQ(f.imu, 2) << f.kind << " at epoch " << f.onset;
    if (f.imu == 2 && f.onset <= onset + 1 && f.end >= last) {
      covered = true;
      const double latency = (static_cast<double>(f.detected) - onset) * 0.01;
      std::printf("stuck IMU 2: kind %s onset epoch %zu detected %.2f s after, excluded to %zu\n", f.kind.c_str(),
                  f.onset, latency, f.end);
      EXPECT_LE(latency, 1.0);
    }
  }
  EXPECT_TRUE(covered);
  EXPECT_GE(w.count(kWarnStuckOutput), 1u);
  const double worst = worstDeviation(*healthy_, r);
  std::printf("stuck IMU: worst |faulty - healthy| = %.2f sigma\n", worst);
  EXPECT_LT(worst, 3.0);
}

TEST_F(SimDriveFusion, GyroBiasStepIsDetectedAndExcluded) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string scratch = test::scratchDir();
  // IMU 1: +2 deg/s on gyro z (131 counts at 65.5 LSB/(deg/s)) from 150 s while driving.
  copySimWithEdit(dir, scratch, [&](std::vector<std::string>& f, double t) {
    if (f[1] != "1" || t < 150.0) return;
    f[4] = std::to_string(std::stol(f[4]) + 131);
  });
  WarningLog w = quiet();
  const FusionResult r = fuseFiles(scratch + "/imu.csv", scratch + "/cluster.yaml", w);
  const std::size_t onset = 15000;
  bool covered = false;
  for (const FaultInterval& f : r.faults) {
    EXPECT_EQ(f.imu, 1) << f.kind << " at epoch " << f.onset;
    if (f.imu == 1 && f.onset <= onset && f.end == r.epochs.size() - 1) {
      covered = true;
      const double latency = (static_cast<double>(f.detected) - onset) * 0.01;
      std::printf("bias step IMU 1: onset epoch %zu (true %zu), detected %.2f s after\n", f.onset, onset, latency);
      EXPECT_LE(latency, 1.0);
      EXPECT_GE(latency, 0.0);
    }
  }
  EXPECT_TRUE(covered);
  const double worst = worstDeviation(*healthy_, r);
  std::printf("bias step: worst |faulty - healthy| = %.2f sigma\n", worst);
  EXPECT_LT(worst, 3.0);
}

TEST_F(SimDriveFusion, RotatedImuFusesLikeTheOthers) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const std::string scratch = test::scratchDir();
  // IMU 3 mounted upside down and turned 90 deg: R_board_sensor = Rz(90) Rx(180). Its counts
  // become R^T counts (exact: a signed permutation), its calibration R^T b and R^T M R.
  Eigen::Matrix3d rot;
  rot << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  ASSERT_NEAR(rot.determinant(), 1.0, 1e-12);
  copySimWithEdit(dir, scratch, [&](std::vector<std::string>& f, double) {
    if (f[1] != "3") return;
    for (int block : {2, 5}) {
      const Eigen::Vector3d v(std::stod(f[block]), std::stod(f[block + 1]), std::stod(f[block + 2]));
      const Eigen::Vector3d s = rot.transpose() * v;
      for (int i = 0; i < 3; ++i) f[block + i] = std::to_string(std::lround(s[i]));
    }
  });
  ClusterDescription c = readClusterDescription(scratch + "/cluster.yaml");
  ImuDescription& d = c.imus[3];
  ASSERT_EQ(d.id, 3);
  ImuCalibration cal = *d.calibration;
  cal.gyroBias = rot.transpose() * cal.gyroBias;
  cal.accelBias = rot.transpose() * cal.accelBias;
  cal.gyroM = rot.transpose() * cal.gyroM * rot;
  cal.accelM = rot.transpose() * cal.accelM * rot;
  writeImuCalibration(scratch + "/calib_imu3.yaml", cal);
  d.rBoardSensor = rot;
  writeClusterDescription(scratch + "/cluster.yaml", c);

  WarningLog w = quiet();
  const FusionResult r = fuseFiles(scratch + "/imu.csv", scratch + "/cluster.yaml", w);
  EXPECT_TRUE(r.faults.empty());
  EXPECT_NEAR(r.gyroWeight.at(3), healthy_->gyroWeight.at(3), 1e-6);
  const double worst = worstDeviation(*healthy_, r);
  std::printf("rotated IMU: worst |rotated - original| = %.2e sigma\n", worst);
  EXPECT_LT(worst, 1e-6);
}

// --- Small synthetic logs ---------------------------------------------------------------

// A rigid board spinning with angular acceleration: each IMU sees the lever-arm terms.
Eigen::Vector3d spinRate(double t) { return {0.1 * std::sin(t), 0.2, 1.0 + 0.5 * std::sin(3 * t)}; }
Eigen::Vector3d spinAccel(double t, const Eigen::Vector3d& r) {
  const Eigen::Vector3d w = spinRate(t), wd(0.1 * std::cos(t), 0.0, 1.5 * std::cos(3 * t));
  return Eigen::Vector3d(0.3, -0.2, 9.8) + wd.cross(r) + w.cross(w.cross(r));
}
std::map<int, std::vector<BoardSample>> spinningBoard(const ClusterDescription& c, std::size_t n, double rate) {
  std::map<int, std::vector<BoardSample>> out;
  for (const ImuDescription& d : c.imus) {
    for (std::size_t k = 0; k < n; ++k) {
      const double t = k / rate;
      BoardSample s;
      s.time = GpsTime(1400000000, 0.0) + t;
      s.gyro = spinRate(t);
      s.accel = spinAccel(t, d.positionM);
      s.rawGyro = s.gyro * (k + 1);  // never repeats: no stuck runs
      s.rawAccel = s.accel;
      out[d.id].push_back(s);
    }
  }
  return out;
}

ClusterDescription squareCluster(int n) {
  ClusterDescription c;
  const double p[4][2] = {{0.005, 0.005}, {-0.005, 0.005}, {-0.005, -0.005}, {0.005, -0.005}};
  for (int i = 0; i < n; ++i) {
    ImuDescription d;
    d.id = i;
    d.positionM = {p[i][0], p[i][1], 0};
    d.calibration = ImuCalibration{};
    c.imus.push_back(d);
  }
  c.rateHz = 100;
  return c;
}

TEST(ClusterFusion, LeverArmTermsCancelAtTheCentroid) {
  const ClusterDescription c = squareCluster(4);
  WarningLog w = quiet();
  FusionOptions o;
  const FusionResult r = ClusterFusion(c, o).fuse(spinningBoard(c, 500, 100), w);
  ASSERT_EQ(r.epochs.size(), 500u);
  for (std::size_t k = 0; k < r.epochs.size(); ++k) {
    ASSERT_TRUE(r.valid[k]);
    EXPECT_NEAR((r.accel[k] - spinAccel(k / 100.0, r.positionM)).norm(), 0.0, 1e-9);
  }
}

TEST(ClusterFusion, CentroidShiftIsCompensatedWhenAnImuIsMissing) {
  const ClusterDescription c = squareCluster(4);
  auto samples = spinningBoard(c, 600, 100);
  // IMU 0 drops out between 2 s and 4 s ("one IMU missing for a while").
  auto& s0 = samples[0];
  s0.erase(std::remove_if(s0.begin(), s0.end(), [&](const BoardSample& s) {
             const double t = s.time - GpsTime(1400000000, 0.0);
             return t > 2.0 && t < 4.0;
           }), s0.end());
  WarningLog w = quiet();
  const FusionResult r = ClusterFusion(c, FusionOptions{}).fuse(samples, w);
  EXPECT_EQ(w.count(kWarnImuGap), 1u);
  double worst = 0;
  for (std::size_t k = 1; k + 1 < r.epochs.size(); ++k) {
    ASSERT_TRUE(r.valid[k]);
    if (k > 205 && k < 395) {
      EXPECT_EQ(r.usedCount[k], 3);
    }
    worst = std::max(worst, (r.accel[k] - spinAccel(k / 100.0, r.positionM)).norm());
  }
  // What is left is the central-difference error of wdot times the few-mm shift.
  EXPECT_LT(worst, 1e-5);
}

TEST(ClusterFusion, SingleImuIsPassedThrough) {
  const ClusterDescription c = squareCluster(1);
  const auto samples = spinningBoard(c, 200, 100);
  WarningLog w = quiet();
  const FusionResult r = ClusterFusion(c, FusionOptions{}).fuse(samples, w);
  ASSERT_EQ(r.epochs.size(), 200u);
  EXPECT_NEAR(r.positionM.x(), 0.005, 1e-12);
  for (std::size_t k = 0; k < 200; ++k) {
    EXPECT_NEAR((r.gyro[k] - samples.at(0)[k].gyro).norm(), 0.0, 1e-12);
    EXPECT_NEAR((r.accel[k] - samples.at(0)[k].accel).norm(), 0.0, 1e-12);
  }
}

TEST(ClusterFusion, SaturatedSamplesAreExcluded) {
  const ClusterDescription c = squareCluster(4);
  auto samples = spinningBoard(c, 300, 100);
  for (std::size_t k = 100; k < 110; ++k) samples[2][k].saturated = true;
  WarningLog w = quiet();
  const FusionResult r = ClusterFusion(c, FusionOptions{}).fuse(samples, w);
  for (std::size_t k = 101; k < 109; ++k) EXPECT_TRUE(r.excluded.at(2)[k]);
  EXPECT_FALSE(r.excluded.at(2)[50]);
  bool found = false;
  for (const FaultInterval& f : r.faults) found = found || (f.imu == 2 && f.kind == "saturated");
  EXPECT_TRUE(found);
}

TEST(ClusterFusion, SelectingAnImuWithoutDataIsAnError) {
  const ClusterDescription c = squareCluster(2);
  auto samples = spinningBoard(c, 50, 100);
  samples.erase(1);
  FusionOptions o;
  o.select = {0, 1};
  WarningLog w = quiet();
  EXPECT_THROW(ClusterFusion(c, o).fuse(samples, w), Error);
  o.select = {0, 7};
  EXPECT_THROW(ClusterFusion(c, o).fuse(samples, w), Error);
}

}  // namespace
}  // namespace slipguard::imu
