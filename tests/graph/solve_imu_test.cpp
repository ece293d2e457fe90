// The tightly coupled smoother (preintegrated cluster IMU factors) on independently simulated
// data (sim_drive_a, scored against its truth) and on the project's own simulator (which knows
// each IMU's true bias), beside the GNSS-only solve of the same files.
#include "solve_test_support.h"
#include "states_csv.h"

#include "slipguard/core/earth.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/ins/error_covariance.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <regex>

namespace slipguard::test {
namespace {

std::string simDriveYaml(const std::string& dir, const std::string& extra) {
  return "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir + "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n" +
         extra;
}
std::string withImu(const std::string& dir) { return "imu: " + dir + "/imu.csv\ncluster: " + dir + "/cluster.yaml\n"; }

struct AttitudeScore {
  double worstTilt = 0, worstHeading = 0, worstHeadingAfterTurn = 0;
  double normalizedTiltRms = 0;  // tilt errors over the solve's own tilt sigmas
};

// Worst tilt (east/north) and heading errors over all epochs, and the heading error from
// `afterS` seconds on (sim_drive_a stands still for 60 s and turns first at about 75 s).
AttitudeScore scoreAttitude(const std::string& statesCsv, const std::vector<io::TruthRecord>& truth, double afterS) {
  AttitudeScore s;
  const auto rows = readStatesCsv(statesCsv);
  EXPECT_FALSE(rows.empty());
  for (const auto& r : rows) {
    const io::TruthRecord* t = truthAt(truth, r.at("gpst"));
    if (!t) continue;
    const Eigen::Vector3d e = attitudeErrorEnuDeg(attitudeOf(r), *t);
    s.worstTilt = std::max({s.worstTilt, std::abs(e.x()), std::abs(e.y())});
    s.worstHeading = std::max(s.worstHeading, std::abs(e.z()));
    const double ze = e.x() / r.at("sd_tilt_e_deg"), zn = e.y() / r.at("sd_tilt_n_deg");
    s.normalizedTiltRms += ze * ze + zn * zn;
    if (r.at("gpst") - rows.front().at("gpst") >= afterS) s.worstHeadingAfterTurn = std::max(s.worstHeadingAfterTurn, std::abs(e.z()));
  }
  s.normalizedTiltRms = std::sqrt(s.normalizedTiltRms / (2.0 * std::max<std::size_t>(rows.size(), 1)));
  return s;
}

void print(const std::string& name, const io::AccuracyScore& s) {
  std::cout << name << ": " << s.epochs << " epochs, fix " << 100.0 * s.fixRate << " %, wrong " << 100.0 * s.wrongFixRate
            << " %, h rms " << 1e3 * s.horizontalRms << " mm, v rms " << 1e3 * s.verticalRms << " mm; IMU-only "
            << s.bridged << ", h rms " << 1e3 * s.bridgedHorizontalRms << " mm, worst " << 1e3 * s.bridgedHorizontalMax << " mm\n";
}

// Issue 9: with the 4-IMU cluster >= 95 % fixed, <= 1 % wrong, horizontal RMS <= 5 cm, roll/pitch
// <= 0.3 deg, heading <= 1 deg after the first turn. Measured: 358/358 fixed, 0 wrong, 3.4 mm /
// 16 mm; tilt <= 0.033 deg, heading <= 0.15 deg; GNSS-only 358/358, 3.8 / 16.5 mm.
TEST(SolveImu, SimDriveClusterBeatsGnssOnlyAndGetsTheAttitude) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  const auto imuConfig = solveYaml(simDriveYaml(dir, withImu(dir)), "cluster");
  const auto gnssConfig = solveYaml(simDriveYaml(dir, ""), "gnss");
  const auto imu = scoreAgainstTruth(solutionOf(imuConfig), truth);
  const auto gnss = scoreAgainstTruth(solutionOf(gnssConfig), truth);
  print("sim_drive_a cluster", imu);
  print("sim_drive_a GNSS-only", gnss);
  EXPECT_EQ(imu.epochs, 358u);
  EXPECT_GE(imu.fixRate, 0.99);
  EXPECT_EQ(imu.wrongFixRate, 0.0);
  EXPECT_LT(imu.horizontalRms, 0.0045);
  EXPECT_LT(imu.verticalRms, 0.019);
  EXPECT_LT(imu.horizontalRms, gnss.horizontalRms);
  // The 8 s tunnel and the 2 s bridge: 10 IMU-only states (Q 7). Measured: 5.2 mm RMS, 6.6 mm worst.
  EXPECT_EQ(imu.bridged, 10u);
  EXPECT_LT(imu.bridgedHorizontalMax, 0.0085);
  EXPECT_EQ(gnss.bridged, 0u);
  const AttitudeScore a = scoreAttitude(imuConfig.outputDir + "/states.csv", truth, 90.0);
  std::cout << "attitude: worst tilt " << a.worstTilt << " deg, heading " << a.worstHeading << " deg, after the turn "
            << a.worstHeadingAfterTurn << " deg; tilt errors / sigmas RMS " << a.normalizedTiltRms << "\n";
  EXPECT_LT(a.worstTilt, 0.05);
  EXPECT_LT(a.worstHeadingAfterTurn, 0.2);
  EXPECT_LT(a.worstHeading, 0.2);
  // The tilt sigmas of states.csv (the marginal covariance, the quaternion tangent's half angle
  // doubled): errors RMS 1.71 of them, so still optimistic; with the half angle it was 3.4.
  EXPECT_NEAR(a.normalizedTiltRms, 1.71, 0.3);
}

// GPS L1 only (single frequency, 5-7 satellites): the GNSS-only batch cannot validate a fix;
// with the cluster it fixes every epoch. Measured: 0 % vs 100 %, h rms 15 mm vs 3.7 mm.
TEST(SolveImu, SimDriveGpsL1FixesOnlyWithTheImu) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  const std::string l1 = "systems: [G]\nfrequencies: 1\n";
  auto yaml = [&](const std::string& extra) {
    return "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir + "/brdc.nav]\nbase_position: header\n" + l1 + extra;
  };
  const auto imu = scoreAgainstTruth(solutionOf(solveYaml(yaml(withImu(dir)), "cluster")), truth);
  const auto gnss = scoreAgainstTruth(solutionOf(solveYaml(yaml(""), "gnss")), truth);
  print("sim_drive_a GPS L1 cluster", imu);
  print("sim_drive_a GPS L1 GNSS-only", gnss);
  EXPECT_GE(imu.fixRate, 0.99);
  EXPECT_EQ(imu.wrongFixRate, 0.0);
  EXPECT_LT(imu.horizontalRms, 0.006);
  EXPECT_LE(gnss.fixRate, 0.05);
  EXPECT_GT(gnss.horizontalRms, 2.0 * imu.horizontalRms);
}

// One MPU6050 (imu_select: [0]). Measured: 358/358 fixed, 3.5 / 16 mm; tilt <= 0.072 deg,
// heading <= 0.30 deg over all epochs, <= 0.078 deg after the first turn.
TEST(SolveImu, SimDriveSingleImu) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  const auto config = solveYaml(simDriveYaml(dir, withImu(dir) + "imu_select: [0]\n"), "single");
  const auto s = scoreAgainstTruth(solutionOf(config), truth);
  print("sim_drive_a IMU 0", s);
  EXPECT_GE(s.fixRate, 0.99);
  EXPECT_EQ(s.wrongFixRate, 0.0);
  EXPECT_LT(s.horizontalRms, 0.0045);
  // Through the tunnel one MPU6050 does worse than the cluster (5.2 mm RMS, 6.7 mm worst).
  // Measured: 7.6 mm RMS, 10.4 mm worst.
  EXPECT_EQ(s.bridged, 10u);
  EXPECT_GT(s.bridgedHorizontalRms, 0.0065);
  EXPECT_LT(s.bridgedHorizontalMax, 0.013);
  const AttitudeScore a = scoreAttitude(config.outputDir + "/states.csv", truth, 90.0);
  std::cout << "IMU 0 attitude: worst tilt " << a.worstTilt << " deg, heading " << a.worstHeading << " deg, after the turn "
            << a.worstHeadingAfterTurn << " deg\n";
  EXPECT_LT(a.worstTilt, 0.1);
  EXPECT_LT(a.worstHeadingAfterTurn, 0.12);
}

// The project's simulator writes each IMU's true bias (imu_bias_truth.csv, after its calibration
// file). The fused IMU's bias is the fusion-weighted mean; its uncalibrated scale and
// misalignment, applied to the specific force of a level board, read as accelerometer bias too
// (up to 3.6 mg on z), so that term joins the truth. Measured over all 301 epochs (12 of them
// IMU-only in GNSS gaps): normalised errors rms 0.7-1.3 per component, worst 3.3 sigma (accel y),
// 1.7 % of accel-y epochs beyond 3.
TEST(SolveImu, OwnSimulatorBiasesAgreeWithTruthWithinTheirSigmas) {
  const std::string dir = testSubfolder("sim");
  sim::runSimulation(sim::loadScenario(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_drive.yaml"), dir);
  const auto config = solveYaml("rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                    "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n" + withImu(dir),
                                "solve");
  // Weights of the fusion from summary.json; scale/misalignment matrices from the truth header.
  std::ifstream summary(config.outputDir + "/summary.json");
  const std::string json((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
  auto weight = [&](const std::string& sensor, int imu) {
    std::smatch m;
    const std::regex re("\"" + sensor + "_weights\": \\{[^}]*\"" + std::to_string(imu) + "\": ([0-9.e-]+)");
    EXPECT_TRUE(std::regex_search(json, m, re)) << sensor << " weight of IMU " << imu;
    return std::stod(m[1]);
  };
  std::map<int, Eigen::Matrix3d> accelScale;
  std::map<long, std::map<int, Eigen::Matrix<double, 6, 1>>> truth;  // second -> imu -> bias
  std::ifstream in(dir + "/imu_bias_truth.csv");
  const std::regex matrixLine(R"(# imu (\d+) accel\s+\[\[(.*)\]\])");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, matrixLine)) {
      std::string numbers = std::regex_replace(m[2].str(), std::regex(R"([\[\],])"), " ");
      std::stringstream ss(numbers);
      Eigen::Matrix3d M;
      for (int i = 0; i < 9; ++i) ss >> M(i / 3, i % 3);
      accelScale[std::stoi(m[1])] = M;
      continue;
    }
    if (line.empty() || line[0] == '#' || line[0] == 'g') continue;
    std::stringstream ss(line);
    std::string field;
    std::getline(ss, field, ',');
    const long second = std::lround(std::stod(field));
    std::getline(ss, field, ',');
    const int imu = std::stoi(field);
    Eigen::Matrix<double, 6, 1> b;
    for (int i = 0; i < 6; ++i) std::getline(ss, field, ','), b[i] = std::stod(field);
    truth[second][imu] = b;
  }
  ASSERT_EQ(accelScale.size(), 4u);
  const Eigen::Vector3d levelForce(0.0, 0.0, 9.79);
  const char* names[6] = {"bgx", "bgy", "bgz", "bax", "bay", "baz"};
  Eigen::Matrix<double, 6, 1> sumZ2 = Eigen::Matrix<double, 6, 1>::Zero(), beyond3 = sumZ2;
  double worst = 0;
  int n = 0;
  for (const auto& r : readStatesCsv(config.outputDir + "/states.csv")) {
    const auto it = truth.find(std::lround(r.at("gpst")));
    if (it == truth.end()) continue;
    Eigen::Matrix<double, 6, 1> fused = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& [imu, b] : it->second) {
      fused.head<3>() += weight("gyro", imu) * b.head<3>();
      fused.tail<3>() += weight("accel", imu) * (b.tail<3>() + (accelScale[imu] - Eigen::Matrix3d::Identity()) * levelForce);
    }
    for (int i = 0; i < 6; ++i) {
      const double z = (r.at(names[i]) - fused[i]) / r.at(std::string("sd_") + names[i]);
      sumZ2[i] += z * z;
      beyond3[i] += std::abs(z) > 3.0;
      worst = std::max(worst, std::abs(z));
    }
    ++n;
  }
  ASSERT_GT(n, 290);
  std::cout << "bias errors over " << n << " epochs: rms z " << (sumZ2 / n).cwiseSqrt().transpose() << ", worst " << worst
            << " sigma, beyond 3 sigma " << (beyond3 / n).transpose() << "\n";
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(std::sqrt(sumZ2[i] / n), 1.6) << names[i] << ": the sigmas are too small for the errors";
    EXPECT_GT(std::sqrt(sumZ2[i] / n), 0.4) << names[i] << ": the sigmas are far too large";
    EXPECT_LE(beyond3[i] / n, 0.03) << names[i];
  }
  EXPECT_LT(worst, 4.0);
}

// An IMU that fails mid-drive (data/sim_imu_fault.yaml: IMU 2's z gyro steps by 1000 deg/h at
// 150 s; data/sim_imu_stuck.yaml: IMU 1 frozen from 150 s): the fusion excludes it and the solve
// stays within 20 % of the healthy drive (issue 9). Measured: h rms 2.5 / 2.5 / 2.4 mm, v rms
// 2.5 / 2.5 / 2.5 mm (healthy / bias step / stuck), all 289 GNSS epochs fixed.
TEST(SolveImu, AFailingImuIsExcludedAndTheSolveStaysWithin20PercentOfTheHealthyRun) {
  // Returns the score and the number of faults the fusion excluded (summary.json).
  auto solveScenario = [](const std::string& name, int& faultsExcluded) {
    const std::string dir = testSubfolder(name);
    sim::runSimulation(sim::loadScenario(std::string(SLIPGUARD_SOURCE_DIR) + "/data/" + name + ".yaml"), dir);
    const auto config = solveYaml("rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                      "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n" + withImu(dir),
                                  "solve");
    std::ifstream summary(config.outputDir + "/summary.json");
    const std::string json((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
    std::smatch m;
    EXPECT_TRUE(std::regex_search(json, m, std::regex("\"faults_excluded\": ([0-9]+)")));
    faultsExcluded = m.empty() ? -1 : std::stoi(m[1]);
    return scoreAgainstTruth(solutionOf(config), io::readTruthCsv(dir + "/truth.csv"));
  };
  int faults = 0;
  const auto healthy = solveScenario("sim_drive", faults);
  print("healthy", healthy);
  EXPECT_EQ(faults, 0);
  for (const std::string faulty : {"sim_imu_fault", "sim_imu_stuck"}) {
    const auto s = solveScenario(faulty, faults);
    print(faulty, s);
    EXPECT_EQ(faults, 1) << faulty << ": the faulty IMU was not excluded (once, to the end)";
    EXPECT_EQ(s.epochs, healthy.epochs);
    EXPECT_GE(s.fixRate, healthy.fixRate - 0.01);
    EXPECT_LE(s.horizontalRms, 1.2 * healthy.horizontalRms) << faulty;
    EXPECT_LE(s.verticalRms, 1.2 * healthy.verticalRms) << faulty;
  }
}

// Free-inertial error growth over an 8 s gap (sim_drive_a's tunnel is 8 s): from every smoothed
// state, the fused IMU alone predicts the antenna 8 s ahead (ins::preintegrate with the
// smoothed bias), scored against truth, beside what the error covariance of `ins-error` /
// `compare-imus` predicts from the same noise model (1 sigma horizontal, biases at their
// instability). Measured (RMS over 350 windows; predicted 1 sigma): cluster 0.014 m (0.062),
// one MPU6050 0.027 m (0.113).
TEST(SolveImu, EightSecondGapErrorGrowthClusterVsOneImuAgainstTheErrorModel) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  const double gap = 8.0;
  std::map<std::string, double> rms, predicted;
  for (const std::string select : {"[0, 1, 2, 3]", "[0]"}) {
    const auto config = solveYaml(simDriveYaml(dir, withImu(dir) + "imu_select: " + select + "\n"), "solve");
    WarningLog warnings;
    warnings.setSink(nullptr);
    const graph::ImuSession imu = graph::readImuSession(config, warnings);
    const auto rows = readStatesCsv(config.outputDir + "/states.csv");
    double sum = 0;
    int n = 0;
    for (const auto& r : rows) {
      const GpsTime t0 = GpsTime::parse(std::to_string(r.at("gpst"))), t1 = t0 + gap;
      Eigen::Vector3d truthAntenna;
      if (t1 - imu.last() > 0.0 || !io::interpolateTruth(truth, t1, truthAntenna)) continue;
      const Eigen::Quaterniond q = attitudeOf(r);
      ins::ImuBias b;
      b << r.at("bgx"), r.at("bgy"), r.at("bgz"), r.at("bax"), r.at("bay"), r.at("baz");
      // From the antenna to the IMU: p = p_ant - C l, v = v_ant - C (w x l) + w_ie x C l.
      const Eigen::Vector3d arm = q * imu.leverArm;
      const Eigen::Vector3d w = imu.nearest(t0).omega_ib_b - b.head<3>();
      const Eigen::Vector3d p = Eigen::Vector3d(r.at("x"), r.at("y"), r.at("z")) - arm;
      const Eigen::Vector3d v = Eigen::Vector3d(r.at("vx"), r.at("vy"), r.at("vz")) - q * w.cross(imu.leverArm) +
                                earthRotationEcef().cross(arm);
      const ins::PredictedState j = ins::preintegrate(imu.samples, t0, t1, b, imu.noise).predict(p, v, q, normalGravityEcef(p), b);
      const Eigen::Vector3d error = j.p + j.q * imu.leverArm - truthAntenna;
      const Geodetic g = ecefToGeodetic(truthAntenna);
      sum += (rotationEcefToEnu(g.lat, g.lon) * error).head<2>().squaredNorm();
      ++n;
    }
    ASSERT_GT(n, 300);
    rms[select] = std::sqrt(sum / n);
    const Geodetic g = ecefToGeodetic(Eigen::Vector3d(rows.front().at("x"), rows.front().at("y"), rows.front().at("z")));
    predicted[select] = ins::propagateErrorCovariance(imu.noiseModel, g.lat, {gap}).back().position.head<2>().norm();
    std::cout << "IMUs " << select << ": horizontal error after " << gap << " s, RMS over " << n << " windows "
              << rms[select] << " m; ins-error / compare-imus covariance 1 sigma " << predicted[select] << " m\n";
  }
  // The error model starts from residual biases at the bias instability, which is what a filter
  // that has just converged knows; the smoother, which sees the whole drive, knows the biases
  // (and the tilt they trade against) far better, so the measured errors are well inside the
  // model's 1 sigma: 0.23 of it for both. What the model must get right is the cluster's
  // advantage: measured 0.53 of one IMU's error, predicted 0.55.
  const std::string cluster = "[0, 1, 2, 3]", single = "[0]";
  const double measuredRatio = rms[cluster] / rms[single], predictedRatio = predicted[cluster] / predicted[single];
  std::cout << "cluster / one IMU after " << gap << " s: measured " << measuredRatio << ", predicted " << predictedRatio << "\n";
  EXPECT_NEAR(measuredRatio, predictedRatio, 0.1);
  EXPECT_LT(measuredRatio, 0.65);
  for (const auto& [select, value] : rms) {
    EXPECT_LT(value, 0.35 * predicted[select]) << select;
    EXPECT_GT(value, 0.15 * predicted[select]) << select;
  }
}

}  // namespace
}  // namespace slipguard::test
