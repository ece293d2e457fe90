// imu_bias_truth.csv against the log: over a static stretch, the mean of each IMU's calibrated
// board-frame output as imu/ reads it (imu.csv + cluster.yaml + calib_imuN.yaml, toBoardFrame)
// minus what an ideal IMU reads there (gravity and Earth rate, imu_kinematics), through the
// IMU's scale/misalignment (which is not bias: R_bs (I + S + M) R_bs^T, from the file's header
// and the error model), equals the mean written bias within the white noise of the stretch;
// before and after a bias step, on an upright and an upside-down IMU.
#include "test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/warnings.h"
#include "slipguard/imu/board_samples.h"
#include "slipguard/imu/cluster_description.h"
#include "slipguard/imu/imu_log.h"
#include "slipguard/io/csv.h"
#include "slipguard/sim/imu_cluster_simulator.h"
#include "slipguard/sim/imu_kinematics.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace slipguard::sim {
namespace {

constexpr double kDph = constants::kDegToRad / 3600.0;
constexpr double kMg = 1e-3 * constants::kStandardGravity;

// 70 s standing; IMU 3 upside down (180 deg about x); IMU 2 steps at 35 s.
const char* kStatic = R"(
seed: 17
start_time: "2024-06-24 08:25:00"
duration_s: 70
base_llh_deg: [35.1548, 136.9661, 60.0]
trajectory:
  - {type: static, duration_s: 70}
gnss: {enabled: false}
board:
  imus:
    - {id: 0, position_m: [0.005, 0.005, 0]}
    - {id: 1, position_m: [-0.005, 0.005, 0]}
    - {id: 2, position_m: [-0.005, -0.005, 0]}
    - {id: 3, position_m: [0.005, -0.005, 0], R_board_sensor: [[1, 0, 0], [0, -1, 0], [0, 0, -1]]}
  faults:
    - {imu: 2, start_s: 35, type: bias_step, gyro_dph: [0, 0, 500], accel_mg: [1.5, 0, 0]}
)";

struct Window {
  double from, to;
};

struct Means {
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  void add(const Eigen::Vector3d& g, const Eigen::Vector3d& a) {
    gyro += g;
    accel += a;
    ++n;
  }
  Means mean() const {
    Means m = *this;
    m.gyro /= static_cast<double>(n);
    m.accel /= static_cast<double>(n);
    return m;
  }
};

TEST(BiasTruth, StaticMeanOfTheCalibratedLogIsTheWrittenBias) {
  const std::string dir = slipguard::test::scratchDir();
  const Scenario scenario = parseScenario(kStatic, dir + "/scenario.yaml");
  runSimulation(scenario, dir);

  // The estimator's side: the log as imu/ reads and calibrates it.
  WarningLog warnings;
  warnings.setSink(nullptr);
  const imu::ClusterDescription cluster = imu::readClusterDescription(dir + "/cluster.yaml");
  const auto board = imu::toBoardFrame(cluster, imu::readImuLog(dir + "/imu.csv", warnings), warnings);
  ASSERT_EQ(warnings.total(), 0u);

  // The simulator's side: the same draws (same seed) give each IMU's scale/misalignment.
  const Trajectory trajectory = makeTrajectory(scenario);
  ImuClusterSimulator models(scenario, trajectory);

  io::CsvReader csv(dir + "/imu_bias_truth.csv");
  std::map<int, std::vector<std::pair<double, Means>>> truth;  // per IMU: (s since start, bias)
  std::vector<std::string> f;
  while (csv.next(f)) {
    Means b;
    b.add({csv.number(f, csv.column("bgx")), csv.number(f, csv.column("bgy")), csv.number(f, csv.column("bgz"))},
          {csv.number(f, csv.column("bax")), csv.number(f, csv.column("bay")), csv.number(f, csv.column("baz"))});
    truth[static_cast<int>(csv.number(f, csv.column("imu")))].push_back({csv.time(f, csv.column("gpst")) - scenario.start, b});
  }
  ASSERT_EQ(truth.size(), 4u);
  for (const auto& [id, rows] : truth) EXPECT_EQ(rows.size(), 71u) << id;

  double significance = 0.0, scaleSignificance = 0.0;  // how far the checks are from trivial
  for (const Window w : {Window{2.0, 33.0}, Window{37.0, 68.0}}) {
    for (std::size_t i = 0; i < scenario.board.imus.size(); ++i) {
      const SimulatedImu& imu = scenario.board.imus[i];
      const Eigen::Matrix3d& R = imu.R_board_sensor;
      const ImuErrorModel& model = models.models()[i];
      Means out, expected, ideal;
      for (const imu::BoardSample& s : board.at(imu.id)) {
        const double t = s.time - scenario.start;
        if (t < w.from || t >= w.to) continue;
        const IdealImuReading r = idealImuReading(trajectory.at(t), imu.position_m, R);
        out.add(s.gyro, s.accel);
        expected.add(R * model.gyroScaleMisalignment() * r.gyro, R * model.accelScaleMisalignment() * r.accel);
        ideal.add(R * r.gyro, R * r.accel);
      }
      Means written;
      for (const auto& [t, b] : truth.at(imu.id))
        if (t >= w.from && t < w.to) written.add(b.gyro, b.accel);
      ASSERT_GT(out.n, 3000u);
      ASSERT_EQ(written.n, 31u);
      const Means o = out.mean(), e = expected.mean(), b = written.mean(), id = ideal.mean();
      // 1 sigma of a mean over the stretch: white density / sqrt(T); the gyro quantisation
      // (0.0153 deg/s steps) is dithered by ~2 LSB of noise and adds nothing systematic.
      const double T = w.to - w.from;
      for (int a = 0; a < 3; ++a) {
        const double sg = imu.spec.gyro.white.maxCoeff() / std::sqrt(T), sa = imu.spec.accel.white.maxCoeff() / std::sqrt(T);
        EXPECT_NEAR(o.gyro[a] - e.gyro[a], b.gyro[a], 4.5 * sg)
            << "IMU " << imu.id << " gyro axis " << a << " window " << w.from << ": " << (o.gyro[a] - e.gyro[a]) / kDph
            << " vs written " << b.gyro[a] / kDph << " deg/h";
        EXPECT_NEAR(o.accel[a] - e.accel[a], b.accel[a], 4.5 * sa)
            << "IMU " << imu.id << " accel axis " << a << " window " << w.from << ": " << (o.accel[a] - e.accel[a]) / kMg
            << " vs written " << b.accel[a] / kMg << " mg";
        significance = std::max(significance, std::abs(b.gyro[a]) / sg);
        scaleSignificance = std::max(scaleSignificance, std::abs(e.accel[a] - id.accel[a]) / sa);
      }
    }
  }
  // The written biases are far from zero against the tolerance (run-to-run alone is 30 deg/h
  // against ~2 deg/h), and scale/misalignment on gravity is several times it: neither check
  // above passes by leaving the term out.
  EXPECT_GT(significance, 20.0);
  EXPECT_GT(scaleSignificance, 5.0);

  // The step is in the truth: IMU 2's written bias moves by it, the others' by their noise only.
  const auto at = [&](int id, double t) {
    for (const auto& [s, b] : truth.at(id))
      if (s == t) return b;
    ADD_FAILURE() << "no bias truth for IMU " << id << " at " << t;
    return Means{};
  };
  // Between two 1 s snapshots the fast instability components (correlation times from 1/16 s)
  // move the bias by ~6 deg/h and ~0.08 mg per axis (1 sigma, MPU6050): 5 sigma allowed.
  EXPECT_NEAR((at(2, 35.0).gyro - at(2, 34.0).gyro).z(), 500.0 * kDph, 30.0 * kDph);
  EXPECT_NEAR((at(2, 35.0).accel - at(2, 34.0).accel).x(), 1.5 * kMg, 0.4 * kMg);
  for (int other : {0, 1, 3}) {
    EXPECT_LT((at(other, 35.0).gyro - at(other, 34.0).gyro).cwiseAbs().maxCoeff(), 30.0 * kDph) << other;
    EXPECT_LT((at(other, 35.0).accel - at(other, 34.0).accel).cwiseAbs().maxCoeff(), 0.4 * kMg) << other;
  }
}

}  // namespace
}  // namespace slipguard::sim
