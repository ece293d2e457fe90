#include "slipguard/imu/allan_analysis.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/imu/interpolation_noise.h"
#include "slipguard/io/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <ostream>

namespace slipguard::imu {
namespace {
std::vector<double> integrateStretch(const std::vector<double>& y, double dt) {
  const double mean = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(y.size());
  std::vector<double> theta(y.size() + 1, 0.0);
  for (std::size_t k = 0; k < y.size(); ++k) theta[k + 1] = theta[k] + (y[k] - mean) * dt;
  return theta;
}

// The stretches of one IMU signal: the given epoch ranges, split where the IMU is out.
std::vector<std::vector<double>> signalStretches(const std::vector<Eigen::Vector3d>& v, int axis,
                                                 const std::vector<std::uint8_t>* usable,
                                                 const std::vector<StaticInterval>& stretches) {
  std::vector<std::vector<double>> out;
  for (const StaticInterval& s : stretches) {
    std::vector<double> cur;
    for (std::size_t k = s.begin; k < s.end && k < v.size(); ++k) {
      if (usable && !(*usable)[k]) {
        if (cur.size() > 2) out.push_back(cur);
        cur.clear();
        continue;
      }
      cur.push_back(v[k][axis]);
    }
    if (cur.size() > 2) out.push_back(cur);
  }
  return out;
}

std::string axisName(int axis) { return std::string(1, "xyz"[axis]); }

// The epochs of `stretches` where `usable` is set.
std::vector<std::uint8_t> stretchMask(const std::vector<std::uint8_t>& usable, const std::vector<StaticInterval>& stretches) {
  std::vector<std::uint8_t> mask(usable.size(), 0);
  for (const StaticInterval& s : stretches)
    for (std::size_t k = s.begin; k < s.end && k < usable.size(); ++k) mask[k] = usable[k];
  return mask;
}

// b of the fused signal: its white noise is sum_i w_i^2 s_i^2 (1 - 3 b_i / m) / tau.
double clusterInterpolationMix(const FusionResult& fusion, int sensor, int axis, const std::vector<std::uint8_t>& mask) {
  double num = 0, den = 0;
  for (int id : fusion.imuIds) {
    const double w = (sensor == 0 ? fusion.gyroWeight : fusion.accelWeight).at(id);
    const ImuNoiseEstimate& e = fusion.noise.at(id);
    const double part = w * w * (sensor == 0 ? e.gyroVariance : e.accelVariance)[axis];
    num += part * interpolationMix(fusion.perImu.at(id).fraction, mask);
    den += part;
  }
  return den > 0 ? num / den : 0.0;
}
}  // namespace

double arwDegPerRootHour(double n) { return n * constants::kRadToDeg * 60.0; }
double vrwMgPerRootHz(double n, double g0) { return n / g0 * 1000.0; }
double biDegPerHour(double b) { return b * constants::kRadToDeg * 3600.0; }
double biMg(double b, double g0) { return b / g0 * 1000.0; }

std::vector<AllanPoint> pooledAllanDeviation(const std::vector<std::vector<double>>& stretches, double dtS,
                                             const AllanOptions& options) {
  if (dtS <= 0) throw Error("Allan deviation: the sampling interval must be positive");
  if (stretches.size() == 1) return overlappingAllanDeviation(stretches.front(), dtS, options);
  std::vector<std::vector<double>> thetas;
  long longest = 0;
  for (const auto& s : stretches) {
    if (s.size() < 3) continue;
    thetas.push_back(integrateStretch(s, dtS));
    longest = std::max<long>(longest, static_cast<long>(s.size()));
  }
  std::vector<AllanPoint> out;
  const long mMax = (longest - 1) / 2;
  long previous = 0;
  for (int i = 0;; ++i) {
    const long m = std::lround(std::pow(10.0, static_cast<double>(i) / options.pointsPerDecade));
    if (m > mMax) break;
    if (m == previous) continue;
    previous = m;
    double sum = 0, edf = 0;
    long terms = 0;
    for (const auto& theta : thetas) {
      const long n = static_cast<long>(theta.size()) - 1;
      if (2 * m > n - 1) continue;
      for (long k = 0; k + 2 * m <= n; ++k) {
        const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
        sum += d * d;
      }
      terms += n + 1 - 2 * m;
      edf += allanEquivalentDof(n, m, -0.5);  // independent stretches: their dof add
    }
    if (terms == 0) continue;
    const double tau = m * dtS;
    AllanPoint p;
    p.m = m;
    p.tauS = tau;
    p.adev = std::sqrt(sum / (2.0 * tau * tau * terms));
    p.edf = edf;
    p.lower = p.adev * std::sqrt(edf / chiSquareQuantile(0.5 + options.confidence / 2.0, edf));
    p.upper = p.adev * std::sqrt(edf / chiSquareQuantile(0.5 - options.confidence / 2.0, edf));
    out.push_back(p);
  }
  return out;
}

std::vector<AllanSeries> analyseCluster(const FusionResult& fusion, const std::vector<StaticInterval>& stretches,
                                        double rateHz, double) {
  std::vector<AllanSeries> out;
  const double dt = 1.0 / rateHz;
  std::vector<std::string> names;
  for (int id : fusion.imuIds) names.push_back(std::to_string(id));
  names.push_back("cluster");
  for (const std::string& name : names) {
    for (int sensor = 0; sensor < 2; ++sensor) {
      for (int axis = 0; axis < 3; ++axis) {
        const bool cluster = name == "cluster";
        const std::vector<Eigen::Vector3d>* v;
        std::vector<std::uint8_t> usable;
        if (cluster) {
          v = sensor == 0 ? &fusion.gyro : &fusion.accel;
          usable = fusion.valid;
        } else {
          const int id = std::stoi(name);
          const EpochSeries& s = fusion.perImu.at(id);
          v = sensor == 0 ? &s.gyro : &s.accel;
          usable.resize(s.available.size());
          for (std::size_t k = 0; k < usable.size(); ++k) usable[k] = s.available[k] && !fusion.excluded.at(id)[k];
        }
        const auto pieces = signalStretches(*v, axis, &usable, stretches);
        if (pieces.empty()) continue;
        AllanSeries a;
        a.imu = name;
        a.sensor = sensor == 0 ? "gyro" : "accel";
        a.axis = axis;
        for (const auto& p : pieces) a.samples += static_cast<long>(p.size());
        a.curve = pooledAllanDeviation(pieces, dt);
        long longest = 0;
        for (const auto& p : pieces) longest = std::max<long>(longest, static_cast<long>(p.size()));
        const std::vector<std::uint8_t> mask = stretchMask(usable, stretches);
        a.interpolationMix = cluster ? clusterInterpolationMix(fusion, sensor, axis, mask)
                                     : interpolationMix(fusion.perImu.at(std::stoi(name)).fraction, mask);
        // The usable taus are limited by the longest stretch, not by the pooled total.
        a.params = extractAllanParameters(a.curve, longest, a.interpolationMix);
        out.push_back(std::move(a));
      }
    }
  }
  return out;
}

NoiseCorrelation noiseCorrelation(const FusionResult& fusion, const std::vector<StaticInterval>& stretches) {
  NoiseCorrelation nc;
  const std::vector<int>& ids = fusion.imuIds;
  nc.imus = static_cast<int>(ids.size());
  if (ids.size() < 2) return nc;
  for (int sensor = 0; sensor < 2; ++sensor) {
    for (int axis = 0; axis < 3; ++axis) {
      // Differences d_i,k = x_i,k - x_i,k-1 where every IMU is usable at k and k-1.
      std::vector<std::vector<double>> d(ids.size());
      for (const StaticInterval& s : stretches) {
        for (std::size_t k = s.begin + 1; k < s.end; ++k) {
          bool all = true;
          for (int id : ids) {
            const EpochSeries& e = fusion.perImu.at(id);
            all = all && e.available[k] && e.available[k - 1] && !fusion.excluded.at(id)[k] && !fusion.excluded.at(id)[k - 1];
          }
          if (!all) continue;
          for (std::size_t i = 0; i < ids.size(); ++i) {
            const EpochSeries& e = fusion.perImu.at(ids[i]);
            const auto& v = sensor == 0 ? e.gyro : e.accel;
            d[i].push_back(v[k][axis] - v[k - 1][axis]);
          }
        }
      }
      if (d[0].size() < 10) continue;
      std::vector<double> mean(ids.size()), sd(ids.size());
      for (std::size_t i = 0; i < ids.size(); ++i) {
        mean[i] = std::accumulate(d[i].begin(), d[i].end(), 0.0) / d[i].size();
        double q = 0;
        for (double x : d[i]) q += (x - mean[i]) * (x - mean[i]);
        sd[i] = std::sqrt(q / d[i].size());
      }
      double sum = 0;
      int pairs = 0;
      for (std::size_t i = 0; i < ids.size(); ++i) {
        for (std::size_t j = i + 1; j < ids.size(); ++j) {
          double c = 0;
          for (std::size_t k = 0; k < d[i].size(); ++k) c += (d[i][k] - mean[i]) * (d[j][k] - mean[j]);
          if (sd[i] > 0 && sd[j] > 0) sum += c / d[i].size() / (sd[i] * sd[j]), ++pairs;
        }
      }
      nc.meanRho[sensor][axis] = pairs ? sum / pairs : 0.0;
    }
  }
  return nc;
}

std::vector<StaticInterval> staticStretches(const FusionResult& fusion, double rateHz, bool all) {
  std::vector<StaticInterval> found = findStaticIntervals(fusion.gyro, fusion.accel, rateHz, {}, &fusion.valid);
  if (all || found.empty()) return found;
  return {longestInterval(found)};
}

StaticInterval windowStretch(const FusionResult& fusion, double rateHz, double t0S, double t1S, const std::string& option) {
  const double n = static_cast<double>(fusion.epochs.size());
  const double spanS = n / rateHz;
  char what[256];
  std::snprintf(what, sizeof what, "%s %g %g: ", option.c_str(), t0S, t1S);
  char span[128];
  std::snprintf(span, sizeof span, "; the record spans 0 to %.2f s (seconds since its first epoch)", spanS);
  if (!(t1S > t0S)) throw Error(std::string(what) + "the end must be after the start" + span);
  if (t0S < 0.0 || t1S > spanS + 1.0 / rateHz) throw Error(std::string(what) + "the window is not inside the record" + span);
  StaticInterval s;
  s.begin = static_cast<std::size_t>(std::clamp(std::ceil(t0S * rateHz), 0.0, n));
  s.end = static_cast<std::size_t>(std::clamp(std::floor(t1S * rateHz), 0.0, n));
  if (s.end <= s.begin + 2) throw Error(std::string(what) + "the window holds fewer than 3 epochs" + span);
  return s;
}

ImuNoiseModel clusterNoiseModel(const std::vector<AllanSeries>& series, const FusionResult& fusion, double rateHz,
                                const std::vector<StaticInterval>& stretches) {
  ImuNoiseModel m;
  m.imusFused = fusion.imuIds;
  m.rateHz = rateHz;
  m.positionM = fusion.positionM;
  bool allObserved = true;
  for (const AllanSeries& s : series) {
    if (s.imu != "cluster") continue;
    const AllanParameters& p = s.params;
    const int a = s.axis;
    if (s.sensor == "gyro") {
      m.gyroWhite[a] = p.white;
      m.gyroBiasInstability[a] = p.biasInstability;
      m.gyroBiasInstabilityTau[a] = p.biasInstabilityTauS;
      m.gyroBiasRandomWalk[a] = p.randomWalkOrBound();
    } else {
      m.accelWhite[a] = p.white;
      m.accelBiasInstability[a] = p.biasInstability;
      m.accelBiasInstabilityTau[a] = p.biasInstabilityTauS;
      m.accelBiasRandomWalk[a] = p.randomWalkOrBound();
    }
    allObserved = allObserved && p.rateRandomWalk.has_value();
  }
  m.biasRandomWalkSource = allObserved ? "allan" : "bias_instability";
  if (!stretches.empty()) {
    m.windowStartS = static_cast<double>(stretches.front().begin) / rateHz;
    m.windowEndS = static_cast<double>(stretches.back().end) / rateHz;
  }
  return m;
}

void writeAllanCsv(const std::string& path, const std::vector<AllanSeries>& series) {
  io::AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "imu,sensor,axis,tau_s,adev_si,lower_si,upper_si,edf\n";
  char buf[256];
  for (const AllanSeries& s : series) {
    for (const AllanPoint& p : s.curve) {
      std::snprintf(buf, sizeof buf, "%s,%s,%s,%.6g,%.6e,%.6e,%.6e,%.4g\n", s.imu.c_str(), s.sensor.c_str(),
                    axisName(s.axis).c_str(), p.tauS, p.adev, p.lower, p.upper, p.edf);
      out << buf;
    }
  }
  file.commit();
}

void writeAllanParamsCsv(const std::string& path, const std::vector<AllanSeries>& series, double g0) {
  io::AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "imu,sensor,axis,white_si,bias_instability_si,bi_tau_s,rrw_si,arw_deg_rt_h,vrw_mg_rt_hz,bi_deg_h,bi_mg\n";
  char buf[512];
  for (const AllanSeries& s : series) {
    const AllanParameters& p = s.params;
    char rrwBuf[64] = "";
    if (p.rateRandomWalk) std::snprintf(rrwBuf, sizeof rrwBuf, "%.6e", *p.rateRandomWalk);
    if (s.sensor == "gyro") {
      std::snprintf(buf, sizeof buf, "%s,gyro,%s,%.6e,%.6e,%.4g,%s,%.6g,,%.6g,\n", s.imu.c_str(), axisName(s.axis).c_str(),
                    p.white, p.biasInstability, p.biasInstabilityTauS, rrwBuf, arwDegPerRootHour(p.white),
                    biDegPerHour(p.biasInstability));
    } else {
      std::snprintf(buf, sizeof buf, "%s,accel,%s,%.6e,%.6e,%.4g,%s,,%.6g,,%.6g\n", s.imu.c_str(), axisName(s.axis).c_str(),
                    p.white, p.biasInstability, p.biasInstabilityTauS, rrwBuf, vrwMgPerRootHz(p.white, g0),
                    biMg(p.biasInstability, g0));
    }
    out << buf;
  }
  file.commit();
}

void printAllanTables(std::ostream& out, const std::vector<AllanSeries>& series, double g0) {
  std::vector<std::string> columns;
  for (const AllanSeries& s : series)
    if (std::find(columns.begin(), columns.end(), s.imu) == columns.end()) columns.push_back(s.imu);
  struct Table {
    const char* title;
    const char* sensor;
    double (*value)(const AllanParameters&, double);
    bool biasInstability;
  };
  const Table tables[] = {
      {"Table 3: accelerometer bias instability, mg", "accel",
       [](const AllanParameters& p, double g) { return biMg(p.biasInstability, g); }, true},
      {"Table 4: velocity random walk (VRW) of accelerometers, mg/sqrt(Hz)", "accel",
       [](const AllanParameters& p, double g) { return vrwMgPerRootHz(p.white, g); }, false},
      {"Table 5: gyro bias instability, deg/h", "gyro",
       [](const AllanParameters& p, double) { return biDegPerHour(p.biasInstability); }, true},
      {"Table 6: angular random walk (ARW) of gyros, deg/sqrt(h)", "gyro",
       [](const AllanParameters& p, double) { return arwDegPerRootHour(p.white); }, false},
  };
  char buf[64];
  for (const Table& t : tables) {
    out << t.title << "\nAxis";
    for (const std::string& c : columns) out << '\t' << (c == "cluster" ? "Cluster" : "IMU_" + c);
    out << '\n';
    for (int axis = 0; axis < 3; ++axis) {
      out << "XYZ"[axis];
      for (const std::string& c : columns) {
        std::string cell = "-";
        for (const AllanSeries& s : series)
          if (s.imu == c && s.sensor == t.sensor && s.axis == axis) {
            std::snprintf(buf, sizeof buf, "%.4g%s", t.value(s.params, g0), t.biasInstability && !s.params.minimumReached ? "*" : "");
            cell = buf;
          }
        out << '\t' << cell;
      }
      out << '\n';
    }
    out << '\n';
  }
  out << "(* bias instability: the curve had not reached its minimum in the record; an upper bound)\n";
}

}  // namespace slipguard::imu
