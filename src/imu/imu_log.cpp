#include "slipguard/imu/imu_log.h"

#include "slipguard/core/error.h"
#include "slipguard/io/atomic_file.h"
#include "slipguard/io/csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace slipguard::imu {
namespace {
// strtod accepts "nan"/"inf": those are counted warnings, anything else that is not a number
// is an error with its line.
bool parseValue(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  while (end && (*end == ' ' || *end == '\r' || *end == '\t')) ++end;
  return end && *end == '\0';
}

std::string formatValue(double v, int digits) {
  char buf[64];
  if (v == std::round(v) && std::fabs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  }
  return buf;
}
}  // namespace

std::map<int, std::vector<ImuSample>> ImuLog::byImu() const {
  std::map<int, std::vector<ImuSample>> out;
  for (const ImuSample& s : samples) out[s.imu].push_back(s);
  return out;
}

ImuLogReader::ImuLogReader(const std::string& path, WarningLog& warnings, bool lenientLastRow)
    : csv_(path), warnings_(warnings), lenientLastRow_(lenientLastRow) {
  cTime_ = csv_.column("gpst");
  cImu_ = csv_.column("imu");
  const char* names[6] = {"gx", "gy", "gz", "ax", "ay", "az"};
  for (int k = 0; k < 6; ++k) cols_[k] = csv_.column(names[k]);
}

bool ImuLogReader::next(ImuSample& s) {
  const std::string& path = csv_.path();
  for (;;) {
    try {
      if (!csv_.next(fields_)) return false;
    } catch (const Error& e) {
      if (!lenientLastRow_ || !csv_.atEnd()) throw;
      warnings_.warn(kWarnTruncatedLastRow, e.message() + ": the last row is cut off, skipped", path, e.line());
      return false;
    }
    const std::vector<std::string>& f = fields_;
    s = ImuSample{};
    s.line = csv_.lineNumber();
    try {
      s.time = GpsTime::parse(f[cTime_]);
    } catch (const Error& e) {
      throw Error("column 'gpst': " + e.message(), path, s.line);
    }
    double id = 0;
    if (!parseValue(f[cImu_], id) || !std::isfinite(id) || id != std::round(id) || id < 0)
      throw Error("column 'imu': expected a non-negative integer id, got '" + f[cImu_] + "'", path, s.line);
    s.imu = static_cast<int>(id);
    double v[6];
    bool finite = true;
    for (int k = 0; k < 6; ++k) {
      if (!parseValue(f[cols_[k]], v[k]))
        throw Error("column '" + csv_.header()[cols_[k]] + "': expected a number, got '" + f[cols_[k]] + "'", path,
                    s.line);
      finite = finite && std::isfinite(v[k]);
    }
    if (!finite) {
      warnings_.warn(kWarnNonFinite, "IMU " + std::to_string(s.imu) + ": NaN or infinite value, row skipped", path,
                     s.line);
      continue;
    }
    s.gyro = {v[0], v[1], v[2]};
    s.accel = {v[3], v[4], v[5]};
    auto last = lastTime_.find(s.imu);
    if (last != lastTime_.end()) {
      if (s.time == last->second) {
        warnings_.warn(kWarnDuplicateRow, "IMU " + std::to_string(s.imu) + ": time " + s.time.toString() +
                                              " repeated, row skipped", path, s.line);
        continue;
      }
      if (s.time < last->second) {
        warnings_.warn(kWarnTimeBackwards, "IMU " + std::to_string(s.imu) + ": time " + s.time.toString() +
                                               " goes back " + std::to_string(last->second - s.time) +
                                               " s, row skipped", path, s.line);
        continue;
      }
    }
    lastTime_[s.imu] = s.time;
    return true;
  }
}

ImuLog readImuLog(const std::string& path, WarningLog& warnings, const io::ProgressFn& progress) {
  ImuLogReader reader(path, warnings);
  std::size_t fileSize = 0;
  if (progress) {
    std::error_code ec;
    fileSize = static_cast<std::size_t>(std::filesystem::file_size(path, ec));
    if (ec) fileSize = 0;
  }
  ImuLog log;
  log.path = path;
  std::size_t rows = 0;
  const std::string stage = "reading " + std::filesystem::path(path).filename().string();
  ImuSample s;
  while (reader.next(s)) {
    if (progress && ++rows % 4096 == 0) progress(stage, reader.bytesRead(), fileSize);
    log.samples.push_back(s);
  }
  if (progress) progress(stage, fileSize, fileSize);
  return log;
}

void writeImuLog(const std::string& path, const std::vector<ImuSample>& samples,
                 const std::vector<std::string>& comment, int decimals) {
  io::AtomicFile file(path);
  std::ostream& out = file.stream();
  for (const std::string& c : comment) out << "# " << c << '\n';
  out << "gpst,imu,gx,gy,gz,ax,ay,az\n";
  for (const ImuSample& s : samples) {
    out << s.time.toString(6) << ',' << s.imu;
    for (int k = 0; k < 3; ++k) out << ',' << formatValue(s.gyro[k], decimals);
    for (int k = 0; k < 3; ++k) out << ',' << formatValue(s.accel[k], decimals);
    out << '\n';
  }
  file.commit();
}

}  // namespace slipguard::imu
