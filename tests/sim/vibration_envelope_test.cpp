// Board vibration follows the speed: scaled by e(v) = v^2 / (v^2 + v_ref^2), it is exactly zero
// while the vehicle stands still, so the noise-free gyro output there is the Earth rate in the
// board frame and nothing else, and the static stretch of the example drive
// (data/sim_drive.yaml) gives `slipguard fuse --noise` the cluster's configured white noise
// instead of the vibration. While driving the vibration is there at e(v) of its amplitude.
// (That its time derivatives are right is checked by trajectory_test.cpp and, end to end, by the
// strapdown oracle with vibration.)
#include "sim_test_scenarios.h"
#include "test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/earth.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/imu/allan_analysis.h"
#include "slipguard/imu/noise_model.h"
#include "slipguard/io/csv.h"
#include "slipguard/sim/imu_kinematics.h"
#include "slipguard/sim/imu_model.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"
#include "slipguard/sim/trajectory.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace slipguard::sim {
namespace {

using constants::kDegToRad;

TEST(VibrationEnvelope, StandstillGyroIsExactlyTheEarthRate) {
  // 10 s static, then driving; one ideal IMU 7 mm off the board centre; vibration configured.
  const Scenario scenario = parseScenario(test::idealDriveScenario(true), "scenario.yaml");
  ASSERT_FALSE(scenario.vibration.frequencies_hz.empty());
  ASSERT_GT(scenario.vibration.attitude_amplitude_rad.norm(), 0.0);
  const Trajectory traj = makeTrajectory(scenario);
  const Eigen::Vector3d lever = scenario.board.imus.at(0).position_m;
  ASSERT_GT(lever.norm(), 0.0);

  // The attitude at rest, built independently: R_eb = R_en(origin) * Rz(pi/2 - psi0).
  const Geodetic llh = ecefToGeodetic(traj.origin());
  const Eigen::Matrix3d R_en = rotationEcefToEnu(llh.lat, llh.lon).transpose();
  const Eigen::Matrix3d Rz =
      Eigen::AngleAxisd(0.5 * constants::kPi - scenario.initial_heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R_eb = R_en * Rz;
  const Eigen::Vector3d earthRateBoard = R_eb.transpose() * earthRotationEcef();

  double worstGyro = 0.0, worstAccel = 0.0;
  for (double t = 0.0; t < 10.0; t += 0.0137) {
    const BoardKinematics b = traj.at(t);
    EXPECT_EQ(b.speed_mps, 0.0) << "t = " << t;
    EXPECT_LT((b.position - traj.origin()).norm(), 1e-9) << "t = " << t;
    EXPECT_LT((b.R_eb - R_eb).norm(), 1e-12) << "t = " << t;
    const IdealImuReading r = idealImuReading(b, lever, Eigen::Matrix3d::Identity());
    worstGyro = std::max(worstGyro, (r.gyro - earthRateBoard).norm());
    // At rest the specific force is minus gravity at the sensor (no vibration, no Coriolis).
    const Eigen::Vector3d f = -(R_eb.transpose() * normalGravityEcef(traj.origin() + R_eb * lever));
    worstAccel = std::max(worstAccel, (r.accel - f).norm());
  }
  std::cout << "standstill with vibration configured: |gyro - Earth rate| <= " << worstGyro << " rad/s, |accel + g| <= "
            << worstAccel << " m/s^2\n";
  EXPECT_LT(worstGyro, 1e-12);
  EXPECT_LT(worstAccel, 1e-9);

  // While driving (12 m/s at 20 s) the vibration is there: the angular rate differs from that of
  // the same drive without vibration by about the vibration rate (0.1 deg per frequency at
  // 0.9-3.1 Hz: ~1e-2 rad/s).
  Scenario still = scenario;
  still.vibration = VibrationSpec();
  const Trajectory smooth = makeTrajectory(still);
  for (double t : {20.0, 20.3, 21.1}) {
    ASSERT_NEAR(traj.at(t).speed_mps, 12.0, 1e-9);
    EXPECT_GT((traj.at(t).omega_eb_b - smooth.at(t).omega_eb_b).norm(), 1e-3) << "t = " << t;
  }
}

TEST(VibrationEnvelope, AmplitudeScalesWithTheSpeedEnvelope) {
  // The vertical bounce (the up component of the position difference to the same drive without
  // vibration) of two trajectories with the same seed and different v_ref is in the ratio
  // e_a(v) / e_b(v) at every speed.
  const Scenario base = parseScenario(test::idealDriveScenario(true), "scenario.yaml");
  Scenario a = base, b = base, none = base;
  a.vibration.full_amplitude_speed_mps = 5.0;
  b.vibration.full_amplitude_speed_mps = 2.0;
  none.vibration = VibrationSpec();
  const Trajectory ta = makeTrajectory(a), tb = makeTrajectory(b), tn = makeTrajectory(none);
  const Geodetic llh = ecefToGeodetic(ta.origin());
  const Eigen::Vector3d up = rotationEcefToEnu(llh.lat, llh.lon).row(2).transpose();
  const auto e = [](double v, double ref) { return v * v / (v * v + ref * ref); };
  int checked = 0;
  for (double t = 10.5; t < 30.0; t += 0.77) {
    const BoardKinematics ka = ta.at(t), kb = tb.at(t), kn = tn.at(t);
    const double v = kn.speed_mps;
    ASSERT_GT(v, 0.0);
    const double ha = up.dot(ka.position - kn.position), hb = up.dot(kb.position - kn.position);
    if (std::abs(hb) < 5e-4) continue;  // near a zero crossing (ECEF positions resolve ~1e-9 m)
    EXPECT_NEAR(ha / hb, e(v, 5.0) / e(v, 2.0), 1e-4) << "t = " << t << ", v = " << v;
    ++checked;
  }
  EXPECT_GE(checked, 10);
  EXPECT_THROW(parseScenario(test::idealDriveScenario(false) +
                                 "vibration: {attitude_amplitude_deg: [0.3, 0.3, 0.1], frequencies_hz: [2], "
                                 "full_amplitude_speed_mps: 0}\n",
                             "scenario.yaml"),
               Error);
}

TEST(VibrationEnvelope, StaticWindowOfTheExampleDriveGivesTheClusterWhiteNoise) {
  // The documented use of the example drive's first static stretch (30 s):
  //   slipguard simulate data/sim_drive.yaml -o sim
  //   slipguard fuse sim/imu.csv --cluster sim/cluster.yaml --noise n.yaml --noise-window 0 28
  // With the vibration running at full amplitude at rest the gyro white noise read there was
  // 6.2 deg/sqrt(h) against ~0.1 configured.
  namespace fs = std::filesystem;
  if (!fs::exists(slipguard::test::slipguardBinary())) GTEST_SKIP() << "slipguard binary not built";
  const std::string example = slipguard::test::sourceDir() + "/data/sim_drive.yaml";
  const Scenario scenario = loadScenario(example);
  ASSERT_FALSE(scenario.vibration.frequencies_hz.empty());
  ASSERT_GE(scenario.segments.size(), 1u);
  ASSERT_EQ(scenario.segments[0].speed_mps, 0.0);
  ASSERT_GE(scenario.segments[0].duration_s, 28.0);

  const std::string dir = slipguard::test::scratchDir();
  const std::string bin = slipguard::test::slipguardBinary();
  std::string out;
  ASSERT_EQ(slipguard::test::runCommand(bin + " simulate " + example + " -o " + dir + "/sim", &out), 0) << out;
  ASSERT_EQ(slipguard::test::runCommand(bin + " fuse " + dir + "/sim/imu.csv --cluster " + dir + "/sim/cluster.yaml -o " + dir +
                                            "/fused.csv --noise " + dir + "/n.yaml --noise-window 0 28",
                                        &out),
            0)
      << out;
  std::cout << out;
  const imu::ImuNoiseModel model = imu::readImuNoiseModel(dir + "/n.yaml");

  // Expected cluster-level white noise from the configured (preset) per-IMU white noise: the
  // fusion weights each IMU by 1 / (its mean-axis variance), normalised, so per axis
  // sigma_c^2 = sum_i w_i^2 sigma_i^2 (sigma / sqrt(N) for N identical IMUs).
  ASSERT_EQ(scenario.board.imus.size(), 4u);
  const auto clusterWhite = [&](bool gyro) {
    std::vector<double> w;
    double sum = 0.0;
    for (const SimulatedImu& s : scenario.board.imus) {
      const Eigen::Vector3d white = gyro ? s.spec.gyro.white : s.spec.accel.white;
      w.push_back(1.0 / white.squaredNorm());
      sum += w.back();
    }
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < w.size(); ++i) {
      const Eigen::Vector3d white = gyro ? scenario.board.imus[i].spec.gyro.white : scenario.board.imus[i].spec.accel.white;
      var += (w[i] / sum) * (w[i] / sum) * white.cwiseProduct(white);
    }
    return Eigen::Vector3d(var.cwiseSqrt());
  };
  for (const SimulatedImu& s : scenario.board.imus) EXPECT_EQ(s.spec.model, "MPU6050");
  const Eigen::Vector3d gyroExpected = clusterWhite(true), accelExpected = clusterWhite(false);
  std::cout << "static window 0-28 s: ARW " << imu::arwDegPerRootHour(model.gyroWhite.mean()) << " deg/sqrt(h) (expected "
            << imu::arwDegPerRootHour(gyroExpected.mean()) << "), VRW " << imu::vrwMgPerRootHz(model.accelWhite.mean())
            << " mg/sqrt(Hz) (expected " << imu::vrwMgPerRootHz(accelExpected.mean()) << ")\n";
  // README (demo): ARW 0.097 deg/sqrt(h), VRW 0.136 mg/sqrt(Hz), the presets predict 0.098 and
  // 0.138. 28 s give each axis to ~10 % (1 sigma) statistically; with this seed the simulation
  // is deterministic, so the measured ratios are asserted to 0.02, the means to 0.01: vibration
  // leaking into the static stretch again (6.2 deg/sqrt(h) before) or a weighting change fails.
  // The IMUs sample at drawn offsets in [0, 2 ms): before the white-noise fit took the
  // interpolation onto the epochs into account, the means read 0.963 and 0.953 of the presets.
  slipguard::test::expectReadmeFigure("demo static window 0-28 s: cluster ARW (deg/sqrt(h))", imu::arwDegPerRootHour(model.gyroWhite.mean()),
                           0.097, 0.02);
  slipguard::test::expectReadmeFigure("demo static window 0-28 s: cluster VRW (mg/sqrt(Hz))", imu::vrwMgPerRootHz(model.accelWhite.mean()),
                           0.136, 0.02);
  slipguard::test::expectReadmeFigure("presets: cluster ARW (deg/sqrt(h))", imu::arwDegPerRootHour(gyroExpected.mean()), 0.098, 0.01);
  slipguard::test::expectReadmeFigure("presets: cluster VRW (mg/sqrt(Hz))", imu::vrwMgPerRootHz(accelExpected.mean()), 0.138, 0.01);
  EXPECT_NEAR(model.gyroWhite.mean() / gyroExpected.mean(), 0.996, 0.01);
  EXPECT_NEAR(model.accelWhite.mean() / accelExpected.mean(), 0.985, 0.01);
  const double gyroRatio[] = {1.002, 0.985, 1.001}, accelRatio[] = {0.976, 0.994, 0.985};
  for (int a = 0; a < 3; ++a) {
    std::printf("  axis %d: white noise / preset gyro %.3f accel %.3f\n", a, model.gyroWhite[a] / gyroExpected[a],
                model.accelWhite[a] / accelExpected[a]);
    EXPECT_NEAR(model.gyroWhite[a] / gyroExpected[a], gyroRatio[a], 0.02) << "gyro axis " << a;
    EXPECT_NEAR(model.accelWhite[a] / accelExpected[a], accelRatio[a], 0.02) << "accel axis " << a;
  }

  // The demo's comparison on the same window (README, "What the demo shows"): IMU 0 alone vs the
  // cluster vs ADIS16465, horizontal 1 sigma after a 10 s gap 0.29 / 0.14 / 0.049 m, longest L1
  // gap 2.1 / 3.2 / 6.2 s (deterministic for the seed: half a printed digit + 1 %).
  ASSERT_EQ(slipguard::test::runCommand(bin + " fuse " + dir + "/sim/imu.csv --cluster " + dir + "/sim/cluster.yaml --imus 0 -o " +
                                            dir + "/single.csv --noise " + dir + "/single.yaml --noise-window 0 28",
                                        &out),
            0)
      << out;
  ASSERT_EQ(slipguard::test::runCommand(bin + " compare-imus --single-noise " + dir + "/single.yaml --cluster-noise " + dir +
                                            "/n.yaml --no-plots -o " + dir + "/compare",
                                        &out),
            0)
      << out;
  io::CsvReader csv(dir + "/compare/compare_imus.csv");
  const double readmeH10[] = {0.29, 0.14, 0.049}, readmeGap[] = {2.1, 3.2, 6.2}, hDigit[] = {0.01, 0.01, 0.001};
  std::vector<std::string> f;
  for (int r = 0; r < 3; ++r) {
    ASSERT_TRUE(csv.next(f));
    const double h10 = csv.number(f, csv.column("h_sigma_10s_m")), gap = csv.number(f, csv.column("gap_l1_s"));
    std::printf("  demo compare-imus %s: horizontal after 10 s %.4g m, gap L1 %.3g s\n", f[0].c_str(), h10, gap);
    EXPECT_NEAR(h10, readmeH10[r], 0.5 * hDigit[r] + 0.01 * readmeH10[r]) << f[0];
    EXPECT_NEAR(gap, readmeGap[r], 0.05 + 0.01 * readmeGap[r]) << f[0];
  }
}

}  // namespace
}  // namespace slipguard::sim
