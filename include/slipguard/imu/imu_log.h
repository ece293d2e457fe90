#pragma once
// The IMU cluster log of DESIGN.md ("imu.csv"): one row per sample of one IMU,
//   gpst,imu,gx,gy,gz,ax,ay,az
// `gpst` = seconds since the GPS epoch with microseconds (parsed exactly into GpsTime), values
// in raw counts or SI as the cluster description says (the log itself does not know which).
// Rows are ordered by time; the IMUs need not be sampled at the same instants.
//
// Reading never crashes on bad rows: a row with a NaN/inf value, a time that goes backwards for
// its IMU, or a duplicated time of the same IMU is skipped and counted in the WarningLog
// (categories below) with its file and line; text that is not a number, a missing column or a
// wrong field count is a slipguard::Error naming the file and line.
#include "slipguard/core/time.h"
#include "slipguard/core/warnings.h"
#include "slipguard/io/csv.h"
#include "slipguard/io/progress.h"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace slipguard::imu {

/// Warning categories counted by readImuLog and ImuLogReader.
inline constexpr const char* kWarnNonFinite = "imu_non_finite_value";
inline constexpr const char* kWarnTimeBackwards = "imu_time_backwards";
inline constexpr const char* kWarnDuplicateRow = "imu_duplicate_time";
inline constexpr const char* kWarnTruncatedLastRow = "imu_truncated_last_row";

/// One sample of one IMU as stored in the log (counts or SI, sensor frame).
struct ImuSample {
  GpsTime time;
  int imu = 0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  long line = 0;  // line in the source file (0 when made in memory)
};

/// All samples of a log, in file order (time order).
struct ImuLog {
  std::string path;
  std::vector<ImuSample> samples;

  /// Samples grouped by IMU id, each in time order.
  std::map<int, std::vector<ImuSample>> byImu() const;
};

/// The log a row at a time (the sliding window reads it as the GNSS epochs advance), with the
/// checks above. `lenientLastRow`: a last row with too few fields (a logger cut off while
/// writing it) is skipped with a counted warning (kWarnTruncatedLastRow) instead of an error.
class ImuLogReader {
 public:
  ImuLogReader(const std::string& path, WarningLog& warnings, bool lenientLastRow = false);
  /// The next good row; false at the end of the log.
  bool next(ImuSample& sample);
  std::size_t bytesRead() { return csv_.bytesRead(); }
  const std::string& path() const { return csv_.path(); }

 private:
  io::CsvReader csv_;
  WarningLog& warnings_;
  bool lenientLastRow_;
  std::size_t cTime_, cImu_, cols_[6];
  std::map<int, GpsTime> lastTime_;
  std::vector<std::string> fields_;
};

/// Reads an IMU cluster log; bad rows are skipped and counted in `warnings`.
/// `progress` (stage "reading <file name>") is told the bytes read of the file's size.
ImuLog readImuLog(const std::string& path, WarningLog& warnings, const io::ProgressFn& progress = {});

/// Writes samples in the log format (atomically: tmp file then rename). `comment` lines are
/// written first as `# ...`. `decimals` = significant digits for values (counts print as
/// integers when they are whole).
void writeImuLog(const std::string& path, const std::vector<ImuSample>& samples,
                 const std::vector<std::string>& comment = {}, int decimals = 10);

}  // namespace slipguard::imu
