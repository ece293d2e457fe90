#include "slipguard/sim/output_files.h"

#include "slipguard/imu/calibration.h"
#include "slipguard/imu/cluster_description.h"
#include "slipguard/io/atomic_file.h"

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <tuple>

namespace slipguard::sim {

ImuCsvWriter::ImuCsvWriter(std::ostream& out, bool counts) : out_(out), counts_(counts) {
  out_ << (counts_ ? "# simulated IMU cluster (slipguard simulate), raw counts\n"
                   : "# simulated IMU cluster (slipguard simulate), SI: rad/s and m/s^2, sensor frame\n");
  out_ << "gpst,imu,gx,gy,gz,ax,ay,az\n";
}

void ImuCsvWriter::write(const ImuRow& row) {
  char buf[320];
  const std::string t = row.time.toString(6);
  int n;
  if (counts_) {
    const auto& g = row.sample.gyroCounts;
    const auto& a = row.sample.accelCounts;
    n = std::snprintf(buf, sizeof buf, "%s,%d,%d,%d,%d,%d,%d,%d\n", t.c_str(), row.imu, g[0], g[1], g[2], a[0], a[1], a[2]);
  } else {
    const auto& g = row.sample.gyro;
    const auto& a = row.sample.accel;
    n = std::snprintf(buf, sizeof buf, "%s,%d,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g\n", t.c_str(), row.imu, g[0], g[1], g[2],
                      a[0], a[1], a[2]);
  }
  out_.write(buf, n);
  ++rows_;
}

namespace {

std::string matrixText(const Eigen::Matrix3d& m) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "[[%.9f, %.9f, %.9f], [%.9f, %.9f, %.9f], [%.9f, %.9f, %.9f]]", m(0, 0), m(0, 1), m(0, 2),
                m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2));
  return buf;
}

}  // namespace

BiasTruthWriter::BiasTruthWriter(std::ostream& out, const BoardSpec& board, const std::vector<ImuErrorModel>& models)
    : out_(out) {
  out_ << "# true bias left in each IMU's output after its calib_imuN.yaml is applied (slipguard simulate):\n"
          "# run-to-run change since the calibration + in-run bias instability + injected bias steps,\n"
          "# board frame, rad/s and m/s^2, once per second; no rows for an IMU while it is stuck.\n"
          "# Not in it: scale factor and misalignment (uncalibrated). The calibrated board-frame output is\n"
          "#   R_bs (I + S + M) R_bs^T * true + bias + noise, with R_bs (I + S + M) R_bs^T per IMU:\n";
  for (std::size_t i = 0; i < board.imus.size(); ++i) {
    const Eigen::Matrix3d& R = board.imus[i].R_board_sensor;
    out_ << "# imu " << board.imus[i].id << " gyro  " << matrixText(R * models[i].gyroScaleMisalignment() * R.transpose())
         << "\n# imu " << board.imus[i].id << " accel " << matrixText(R * models[i].accelScaleMisalignment() * R.transpose())
         << "\n";
  }
  out_ << "gpst,imu,bgx,bgy,bgz,bax,bay,baz\n";
}

void BiasTruthWriter::write(const BiasTruthRow& r) {
  char buf[320];
  const int n = std::snprintf(buf, sizeof buf, "%s,%d,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e\n", r.time.toString(6).c_str(), r.imu,
                              r.gyro.x(), r.gyro.y(), r.gyro.z(), r.accel.x(), r.accel.y(), r.accel.z());
  out_.write(buf, n);
}

imu::ClusterDescription clusterDescriptionOf(const BoardSpec& board, bool withCalibration) {
  imu::ClusterDescription c;
  c.rateHz = board.rate_hz;
  c.leverArmAntennaM = board.lever_arm_antenna_m;
  for (const SimulatedImu& imu : board.imus) {
    imu::ImuDescription d;
    d.id = imu.id;
    d.model = imu.spec.model;
    d.positionM = imu.position_m;
    d.rBoardSensor = imu.R_board_sensor;
    const bool counts = withCalibration && imu.spec.gyro_lsb_per_dps > 0.0 && imu.spec.accel_lsb_per_g > 0.0;
    d.units = counts ? imu::ImuUnits::Counts : imu::ImuUnits::Si;
    if (counts) {
      d.gyroLsbPerDps = imu.spec.gyro_lsb_per_dps;
      d.accelLsbPerG = imu.spec.accel_lsb_per_g;
    }
    d.g0 = imu.spec.g0;
    if (withCalibration) d.calibrationFile = "calib_imu" + std::to_string(imu.id) + ".yaml";
    c.imus.push_back(d);
  }
  return c;
}

void writeClusterYaml(const std::string& path, const BoardSpec& board, bool withCalibration) {
  imu::writeClusterDescription(path, clusterDescriptionOf(board, withCalibration),
                               {"IMU cluster of a slipguard simulation (positions in the board frame, m)"});
}

void writeCalibrationYaml(const std::string& path, const imu::ImuCalibration& c) {
  imu::writeImuCalibration(path, c, {"corrected = M * (raw_si - bias), sensor frame"});
}

void writeTruthHeader(std::ostream& out) { out << "gpst,x,y,z,vx,vy,vz,qw,qx,qy,qz\n"; }

void writeTruthRow(std::ostream& out, const TruthRow& r) {
  char buf[400];
  Eigen::Quaterniond q = r.q_eb.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one sign convention: w >= 0
  const int n = std::snprintf(buf, sizeof buf, "%s,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.12f,%.12f,%.12f,%.12f\n",
                              r.time.toString(6).c_str(), r.position.x(), r.position.y(), r.position.z(), r.velocity.x(),
                              r.velocity.y(), r.velocity.z(), q.w(), q.x(), q.y(), q.z());
  out.write(buf, n);
}

void writeSlipsTruth(const std::string& path, std::vector<SlipRecord> slips) {
  std::stable_sort(slips.begin(), slips.end(), [](const SlipRecord& a, const SlipRecord& b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.sat != b.sat) return a.sat < b.sat;
    return a.signal < b.signal;
  });
  io::AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "gpst,sat,signal,cycles,lli,kind\n";
  for (const SlipRecord& s : slips)
    out << s.time.toString(3) << "," << s.sat << "," << s.signal << "," << s.cycles << "," << (s.lli ? 1 : 0) << "," << s.kind
        << "\n";
  file.commit();
}

void writeAmbiguitiesTruth(const std::string& path, std::vector<AmbiguityTruthRecord> records) {
  std::stable_sort(records.begin(), records.end(), [](const AmbiguityTruthRecord& a, const AmbiguityTruthRecord& b) {
    if (a.time != b.time) return a.time < b.time;
    return std::tie(a.receiver, a.sat, a.signal) < std::tie(b.receiver, b.sat, b.signal);
  });
  io::AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "gpst,receiver,sat,signal,integer\n";
  for (const AmbiguityTruthRecord& r : records)
    out << r.time.toString(3) << ',' << r.receiver << ',' << r.sat << ',' << r.signal << ',' << r.integer << '\n';
  file.commit();
}

void writeWetDelayTruth(const std::string& path, const std::vector<WetDelayTruthRecord>& records) {
  io::AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "gpst,rover_zwd_m,base_zwd_m\n";
  char buf[64];
  for (const WetDelayTruthRecord& r : records) {
    std::snprintf(buf, sizeof buf, ",%.5f,%.5f\n", r.rover, r.base);
    out << r.time.toString(3) << buf;
  }
  file.commit();
}

void writeIonosphereTruth(const std::string& path, const std::vector<IonosphereTruthRecord>& records) {
  io::AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "gpst,sat,rover_l1_m,base_l1_m\n";
  char buf[64];
  for (const IonosphereTruthRecord& r : records) {
    std::snprintf(buf, sizeof buf, ",%.5f,%.5f\n", r.rover, r.base);
    out << r.time.toString(3) << ',' << r.sat << buf;
  }
  file.commit();
}

}  // namespace slipguard::sim
