#pragma once
// Writers for the simulator's outputs in the formats of DESIGN.md (the same layout as the
// independent simulator's ../shared/data/sim_drive_a): imu.csv, cluster.yaml, calib_imuN.yaml,
// truth.csv, slips_truth.csv; and imu_bias_truth.csv, which only this simulator writes. All go through io::AtomicFile (tmp file, renamed on success).
#include "slipguard/core/time.h"
#include "slipguard/imu/cluster_description.h"
#include "slipguard/sim/imu_cluster_simulator.h"
#include "slipguard/sim/imu_error_model.h"
#include "slipguard/sim/scenario.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <iosfwd>
#include <string>
#include <vector>

namespace slipguard::sim {

/// Streams imu.csv rows: counts as integers, SI values with 15 significant digits.
class ImuCsvWriter {
 public:
  ImuCsvWriter(std::ostream& out, bool counts);
  void write(const ImuRow& row);
  std::size_t rows() const { return rows_; }

 private:
  std::ostream& out_;
  bool counts_;
  std::size_t rows_ = 0;
};

/// Streams imu_bias_truth.csv: `gpst,imu,bgx,bgy,bgz,bax,bay,baz`, the bias left in each IMU's
/// calibrated board-frame output (BiasTruthRow), SI. The `#` header says what is in it and gives
/// each IMU's scale/misalignment (I + S + M) in the board frame, which is not in it.
class BiasTruthWriter {
 public:
  BiasTruthWriter(std::ostream& out, const BoardSpec& board, const std::vector<ImuErrorModel>& models);
  void write(const BiasTruthRow& row);

 private:
  std::ostream& out_;
};

/// The board as the cluster description of imu/ (the one cluster.yaml format); calibration
/// files are named calib_imu<id>.yaml when `withCalibration` (the error model is on).
imu::ClusterDescription clusterDescriptionOf(const BoardSpec& board, bool withCalibration);
/// cluster.yaml through imu::writeClusterDescription.
void writeClusterYaml(const std::string& path, const BoardSpec& board, bool withCalibration);
/// calib_imuN.yaml through imu::writeImuCalibration.
void writeCalibrationYaml(const std::string& path, const imu::ImuCalibration& calibration);

struct TruthRow {
  GpsTime time;
  Eigen::Vector3d position, velocity;
  Eigen::Quaterniond q_eb;
};
void writeTruthHeader(std::ostream& out);
void writeTruthRow(std::ostream& out, const TruthRow& row);

struct SlipRecord {
  GpsTime time;
  std::string sat, signal;
  long cycles = 0;
  bool lli = false;
  std::string kind;  // "injected" or "reacquisition"
};
/// slips_truth.csv, sorted by time, then satellite and signal.
void writeSlipsTruth(const std::string& path, std::vector<SlipRecord> slips);

/// The integer ambiguity of one receiver's carrier from `time` on (until its next record): the
/// simulated phase is range / lambda + integer + a fractional offset per receiver and carrier
/// that cancels in a double difference.
struct AmbiguityTruthRecord {
  GpsTime time;
  std::string receiver;  // "rover" or "base"
  std::string sat, signal;
  long integer = 0;
};
/// ambiguities_truth.csv (`gpst,receiver,sat,signal,integer`), sorted by time, then receiver,
/// satellite and signal.
void writeAmbiguitiesTruth(const std::string& path, std::vector<AmbiguityTruthRecord> records);

/// The residual zenith wet delay of both receivers at one epoch (m, what Saastamoinen leaves;
/// the rover's includes gnss.tropo_residual_m).
struct WetDelayTruthRecord {
  GpsTime time;
  double rover = 0.0, base = 0.0;
};
/// wet_delay_truth.csv (`gpst,rover_zwd_m,base_zwd_m`), one row per epoch.
void writeWetDelayTruth(const std::string& path, const std::vector<WetDelayTruthRecord>& records);

/// The slant ionospheric delay of one satellite at both receivers at one epoch (m of group delay
/// at f_L1; 0 at a receiver that does not see it).
struct IonosphereTruthRecord {
  GpsTime time;
  std::string sat;
  double rover = 0.0, base = 0.0;
};
/// ionosphere_truth.csv (`gpst,sat,rover_l1_m,base_l1_m`), by epoch and satellite.
void writeIonosphereTruth(const std::string& path, const std::vector<IonosphereTruthRecord>& records);

}  // namespace slipguard::sim
