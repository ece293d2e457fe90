#include "slipguard/imu/consistency_test.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace slipguard::imu {
namespace {
using Vector6d = Eigen::Matrix<double, 6, 1>;

double medianOf(std::vector<double>& v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2) return v[mid];
  const double upper = v[mid];
  const double lower = *std::max_element(v.begin(), v.begin() + mid);
  return 0.5 * (lower + upper);
}

Eigen::Vector3d componentMedian(const std::vector<Eigen::Vector3d>& values) {
  Eigen::Vector3d m;
  thread_local std::vector<double> c;
  c.resize(values.size());
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t i = 0; i < values.size(); ++i) c[i] = values[i][axis];
    m[axis] = medianOf(c);
  }
  return m;
}

// Stretches of epochs where flag[k] is set, as [first, last] pairs.
std::vector<std::pair<std::size_t, std::size_t>> runsOf(const std::vector<std::uint8_t>& flag) {
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t k = 0; k < flag.size();) {
    if (!flag[k]) {
      ++k;
      continue;
    }
    std::size_t e = k;
    while (e + 1 < flag.size() && flag[e + 1]) ++e;
    runs.emplace_back(k, e);
    k = e + 1;
  }
  return runs;
}

bool earlierFault(const FaultInterval& a, const FaultInterval& b) {
  return a.onset < b.onset || (a.onset == b.onset && a.imu < b.imu);
}

// Each IMU's residual against the median of the others, and the signal it is relative to; `has`
// = the number of usable IMUs at the epoch (0: not tested there).
struct Residuals {
  std::vector<int> ids;
  std::size_t epochs = 0;
  std::vector<std::vector<Vector6d>> residual, reference;
  std::vector<std::vector<std::uint8_t>> has;
};

Residuals residualsAgainstOthers(const std::map<int, EpochSeries>& series, const std::map<int, Eigen::Vector3d>& leverArm,
                                 double rateHz) {
  Residuals out;
  for (const auto& [id, s] : series) out.ids.push_back(id);
  const int n = static_cast<int>(out.ids.size());
  const std::size_t epochs = out.epochs = series.begin()->second.available.size();
  // Index-based views (the loops below run per epoch: no map look-ups or allocations there).
  std::vector<const EpochSeries*> ser;
  std::vector<Eigen::Vector3d> lever;
  for (int id : out.ids) ser.push_back(&series.at(id)), lever.push_back(leverArm.at(id));
  auto usableAt = [&](int i, std::size_t k) { return ser[i]->available[k] && !ser[i]->stuck[k] && !ser[i]->saturated[k]; };

  // Robust angular rate and its derivative, to move every accelerometer to the centroid.
  std::vector<Eigen::Vector3d> omega(epochs, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> scratch;
  scratch.reserve(n);
  for (std::size_t k = 0; k < epochs; ++k) {
    scratch.clear();
    for (int i = 0; i < n; ++i)
      if (usableAt(i, k)) scratch.push_back(ser[i]->gyro[k]);
    if (!scratch.empty()) omega[k] = componentMedian(scratch);
  }
  auto omegaDot = [&](std::size_t k) {
    const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < epochs ? k + 1 : k;
    return b > a ? Eigen::Vector3d((omega[b] - omega[a]) * rateHz / static_cast<double>(b - a)) : Eigen::Vector3d::Zero();
  };

  out.residual.assign(n, std::vector<Vector6d>(epochs, Vector6d::Zero()));
  out.reference.assign(n, std::vector<Vector6d>(epochs, Vector6d::Zero()));
  out.has.assign(n, std::vector<std::uint8_t>(epochs, 0));
  std::vector<int> set;
  std::vector<Eigen::Vector3d> moved(n), og, oa;
  set.reserve(n);
  og.reserve(n);
  oa.reserve(n);
  for (std::size_t k = 0; k < epochs; ++k) {
    set.clear();
    for (int i = 0; i < n; ++i)
      if (usableAt(i, k)) set.push_back(i);
    if (set.size() < 2) continue;
    const Eigen::Vector3d w = omega[k], wd = omegaDot(k);
    for (int i : set) moved[i] = ser[i]->accel[k] - wd.cross(lever[i]) - w.cross(w.cross(lever[i]));
    for (int i : set) {
      og.clear();
      oa.clear();
      for (int j : set)
        if (j != i) og.push_back(ser[j]->gyro[k]), oa.push_back(moved[j]);
      const Eigen::Vector3d mg = componentMedian(og), ma = componentMedian(oa);
      out.residual[i][k] << ser[i]->gyro[k] - mg, moved[i] - ma;
      out.reference[i][k] << mg.cwiseAbs(), ma.cwiseAbs();
      out.has[i][k] = static_cast<std::uint8_t>(set.size());
    }
  }
  return out;
}

// Per-channel noise of the residual, and (without calibration) its constant relative bias.
ConsistencyNoise noiseOf(const Residuals& r, const ConsistencyOptions& options) {
  ConsistencyNoise noise;
  for (std::size_t i = 0; i < r.ids.size(); ++i) {
    Vector6d sigma, offset = Vector6d::Zero();
    for (int c = 0; c < 6; ++c) {
      std::vector<double> x;
      for (std::size_t k = 0; k < r.epochs; ++k)
        if (r.has[i][k]) x.push_back(r.residual[i][k][c]);
      sigma[c] = std::sqrt(robustDifferenceVariance(x));
      if (options.removeRelativeBias && !x.empty()) offset[c] = medianOf(x);
    }
    noise.sigma[r.ids[i]] = sigma;
    noise.offset[r.ids[i]] = offset;
  }
  return noise;
}

// Stuck and saturated stretches are excluded as they are.
ConsistencyResult excludeStuckAndSaturated(const std::map<int, EpochSeries>& series, const ConsistencyOptions& options,
                                           const ConsistencyBlock& block) {
  ConsistencyResult result;
  for (const auto& [id, s] : series) {
    std::vector<std::uint8_t>& ex = result.excluded[id];
    ex.assign(s.available.size(), 0);
    for (const char* kind : {"stuck", "saturated"}) {
      const std::vector<std::uint8_t>& flag = std::string(kind) == "stuck" ? s.stuck : s.saturated;
      for (const auto& [a, b] : runsOf(flag)) {
        for (std::size_t k = a; k <= b; ++k) ex[k] = 1;
        if (a < block.reportFrom || a >= block.reportTo) continue;
        const std::size_t known = std::string(kind) == "stuck" ? std::min(b, a + options.stuckMinRun - 1) : a;
        result.faults.push_back({id, kind, a, known, b, 0.0});
      }
    }
  }
  return result;
}

void testResiduals(const Residuals& r, const ConsistencyNoise& noise, double rateHz, const ConsistencyOptions& options,
                   const ConsistencyBlock& block, ConsistencyResult& result, WarningLog& warnings) {
  const std::size_t epochs = r.epochs;
  const std::vector<int>& ids = r.ids;
  const std::size_t n = ids.size();
  auto reported = [&](std::size_t a) { return a >= block.reportFrom && a < block.reportTo; };
  auto epochName = [&](std::size_t k) { return std::to_string(k + block.firstEpoch); };
  const long window = std::max(1L, std::lround(options.windowS * rateHz));
  const long hold = std::lround(options.holdS * rateHz);
  std::vector<std::vector<std::uint8_t>> failOf(n);
  std::vector<std::vector<double>> ratioOf(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<Vector6d>& d = r.residual[i];
    const std::vector<std::uint8_t>& h = r.has[i];
    const Vector6d& sigma = noise.sigma.at(ids[i]);
    const Vector6d& offset = noise.offset.at(ids[i]);
    // Trailing window mean and the test.
    std::vector<std::uint8_t>& fail = failOf[i];
    fail.assign(epochs, 0);
    std::vector<std::uint8_t> unassigned(epochs, 0);
    std::vector<double>& ratio = ratioOf[i];
    ratio.assign(epochs, 0.0);
    Vector6d sum = Vector6d::Zero(), refSum = Vector6d::Zero();
    long count = 0;
    for (std::size_t k = 0; k < epochs; ++k) {
      if (h[k]) sum += d[k] - offset, refSum += r.reference[i][k], ++count;
      if (k >= static_cast<std::size_t>(window)) {
        const std::size_t old = k - window;
        if (h[old]) sum -= d[old] - offset, refSum -= r.reference[i][old], --count;
      }
      if (!h[k] || count < (window + 1) / 2) continue;
      const Vector6d mean = sum / count, ref = refSum / count;
      double worst = 0.0;
      for (int c = 0; c < 6; ++c) {
        const bool gyro = c < 3;
        const double thr = options.kSigma * sigma[c] / std::sqrt(static_cast<double>(count)) +
                           (gyro ? options.gyroRelative : options.accelRelative) * ref[c] +
                           (gyro ? options.gyroFloorRps : options.accelFloorMps2);
        worst = std::max(worst, std::fabs(mean[c]) / thr);
      }
      ratio[k] = worst;
      if (worst > 1.0) (h[k] >= 3 ? fail : unassigned)[k] = 1;
    }
    for (const auto& [a, b] : runsOf(unassigned))
      if (reported(a))
        warnings.warn(kWarnUnassignedDisagreement, "IMU " + std::to_string(ids[i]) +
                                                       " disagrees with the only other IMU from epoch " + epochName(a) +
                                                       " to " + epochName(b) + ": kept (cannot tell which is faulty)");
  }
  // One faulty IMU among healthy ones is what the test isolates. Where half or more of the
  // usable IMUs fail together the array itself disagrees (lever arms or scale factors under
  // violent motion): nobody is excluded for it, and the stretch is counted.
  std::vector<std::uint8_t> arrayDisagrees(epochs, 0);
  for (std::size_t k = 0; k < epochs; ++k) {
    int failing = 0, tested = 0;
    for (std::size_t i = 0; i < n; ++i) failing += failOf[i][k], tested += r.has[i][k] ? 1 : 0;
    if (tested > 0 && 2 * failing >= tested) {
      arrayDisagrees[k] = 1;
      for (std::size_t i = 0; i < n; ++i) failOf[i][k] = 0;
    }
  }
  for (const auto& [a, b] : runsOf(arrayDisagrees))
    if (reported(a))
      warnings.warn(kWarnArrayDisagreement,
                    "half or more of the IMUs disagree for epochs " + epochName(a) + ".." + epochName(b) + ": none excluded");
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<std::uint8_t>& fail = failOf[i];
    const std::vector<double>& ratio = ratioOf[i];
    // A run of failures excludes the IMU from the start of its first failing window to `hold`
    // after its last failure; runs closer than that merge.
    std::vector<std::uint8_t>& ex = result.excluded[ids[i]];
    std::vector<FaultInterval> mine;
    for (const auto& [a, b] : runsOf(fail)) {
      FaultInterval f{ids[i], "inconsistent", a >= static_cast<std::size_t>(window) ? a - window + 1 : 0, a,
                      std::min(epochs - 1, b + static_cast<std::size_t>(hold)), 0.0};
      for (std::size_t k = a; k <= b; ++k) f.peakRatio = std::max(f.peakRatio, ratio[k]);
      if (!mine.empty() && f.onset <= mine.back().end + 1) {
        mine.back().end = f.end;
        mine.back().peakRatio = std::max(mine.back().peakRatio, f.peakRatio);
      } else {
        mine.push_back(f);
      }
    }
    for (const FaultInterval& f : mine) {
      for (std::size_t k = f.onset; k <= f.end; ++k) ex[k] = 1;
      if (!reported(f.detected)) continue;
      warnings.warn(kWarnFaultExcluded, "IMU " + std::to_string(ids[i]) + " inconsistent with the array: excluded for epochs " +
                                            epochName(f.onset) + ".." + epochName(f.end));
      result.faults.push_back(f);
    }
  }
}

}  // namespace

ConsistencyNoise estimateConsistencyNoise(const std::map<int, EpochSeries>& series,
                                          const std::map<int, Eigen::Vector3d>& leverArm, double rateHz,
                                          const ConsistencyOptions& options) {
  if (series.size() < 2) return {};
  return noiseOf(residualsAgainstOthers(series, leverArm, rateHz), options);
}

ConsistencyResult runConsistencyTest(const std::map<int, EpochSeries>& series,
                                     const std::map<int, Eigen::Vector3d>& leverArm, double rateHz,
                                     const ConsistencyOptions& options, WarningLog& warnings) {
  ConsistencyResult result = excludeStuckAndSaturated(series, options, {});
  if (series.size() >= 2) {
    const Residuals r = residualsAgainstOthers(series, leverArm, rateHz);
    testResiduals(r, noiseOf(r, options), rateHz, options, {}, result, warnings);
  }
  std::sort(result.faults.begin(), result.faults.end(), earlierFault);
  return result;
}

ConsistencyResult runConsistencyTest(const std::map<int, EpochSeries>& series,
                                     const std::map<int, Eigen::Vector3d>& leverArm, double rateHz,
                                     const ConsistencyOptions& options, const ConsistencyNoise& noise,
                                     const ConsistencyBlock& block, WarningLog& warnings) {
  ConsistencyResult result = excludeStuckAndSaturated(series, options, block);
  if (series.size() >= 2)
    testResiduals(residualsAgainstOthers(series, leverArm, rateHz), noise, rateHz, options, block, result, warnings);
  std::sort(result.faults.begin(), result.faults.end(), earlierFault);
  return result;
}

}  // namespace slipguard::imu
