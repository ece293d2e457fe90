#include "slipguard/io/truth_file.h"

#include "slipguard/core/error.h"
#include "slipguard/io/atomic_file.h"
#include "slipguard/io/csv.h"

#include <algorithm>
#include <cmath>

namespace slipguard::io {

std::vector<TruthRecord> readTruthCsv(const std::string& path) {
  CsvReader csv(path);
  const std::size_t t = csv.column("gpst");
  const std::size_t cols[10] = {csv.column("x"),  csv.column("y"),  csv.column("z"),  csv.column("vx"),
                                csv.column("vy"), csv.column("vz"), csv.column("qw"), csv.column("qx"),
                                csv.column("qy"), csv.column("qz")};
  std::vector<TruthRecord> truth;
  std::vector<std::string> f;
  while (csv.next(f)) {
    TruthRecord r;
    r.time = csv.time(f, t);
    double v[10];
    for (int i = 0; i < 10; ++i) v[i] = csv.number(f, cols[i]);
    r.position = {v[0], v[1], v[2]};
    r.velocity = {v[3], v[4], v[5]};
    r.q_eb = Eigen::Quaterniond(v[6], v[7], v[8], v[9]);
    if (std::abs(r.q_eb.norm() - 1.0) > 1e-3) throw Error("attitude quaternion is not unit length", path, csv.lineNumber());
    r.q_eb.normalize();
    if (!truth.empty() && !(truth.back().time < r.time))
      throw Error("time does not increase (" + r.time.toString() + " after " + truth.back().time.toString() + ")",
                  path, csv.lineNumber());
    truth.push_back(r);
  }
  if (truth.empty()) throw Error("no truth rows", path);
  return truth;
}

bool interpolateTruth(const std::vector<TruthRecord>& truth, const GpsTime& t, Eigen::Vector3d& position,
                      double maxGap) {
  if (truth.empty() || t < truth.front().time || t > truth.back().time) return false;
  const auto upper = std::lower_bound(truth.begin(), truth.end(), t,
                                      [](const TruthRecord& r, const GpsTime& time) { return r.time < time; });
  if (upper->time == t) {
    position = upper->position;
    return true;
  }
  const auto lower = upper - 1;
  const double span = upper->time - lower->time;
  if (span > maxGap) return false;
  const double a = (t - lower->time) / span;
  position = (1.0 - a) * lower->position + a * upper->position;
  return true;
}

std::vector<SlipTruth> readSlipsTruthCsv(const std::string& path) {
  CsvReader csv(path);
  const std::size_t t = csv.column("gpst"), sat = csv.column("sat"), signal = csv.column("signal"),
                    cycles = csv.column("cycles"), lli = csv.column("lli"), kind = csv.column("kind");
  std::vector<SlipTruth> slips;
  std::vector<std::string> f;
  while (csv.next(f)) {
    SlipTruth s;
    s.time = csv.time(f, t);
    s.sat = f[sat];
    s.signal = f[signal];
    const double c = csv.number(f, cycles);
    if (c != std::round(c)) throw Error("cycles must be an integer, got '" + f[cycles] + "'", path, csv.lineNumber());
    s.cycles = std::lround(c);
    s.lli = static_cast<int>(csv.number(f, lli));
    s.kind = f[kind];
    if (s.kind != "injected" && s.kind != "reacquisition")
      throw Error("kind must be 'injected' or 'reacquisition', got '" + s.kind + "'", path, csv.lineNumber());
    slips.push_back(s);
  }
  return slips;
}

void writeSlipsTruthCsv(const std::string& path, const std::vector<SlipTruth>& slips) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "gpst,sat,signal,cycles,lli,kind\n";
  for (const SlipTruth& s : slips)
    out << s.time.toString(3) << "," << s.sat << "," << s.signal << "," << s.cycles << "," << s.lli << "," << s.kind << "\n";
  file.commit();
}

}  // namespace slipguard::io
