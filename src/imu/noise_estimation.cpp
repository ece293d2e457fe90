#include "slipguard/imu/noise_estimation.h"

#include "slipguard/imu/interpolation_noise.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace slipguard::imu {
namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}
}  // namespace

double robustDifferenceVariance(const std::vector<double>& values) {
  if (values.size() < 3) return 0.0;
  std::vector<double> d(values.size() - 1);
  for (std::size_t i = 1; i < values.size(); ++i) d[i - 1] = values[i] - values[i - 1];
  const double m = median(d);
  std::vector<double> dev(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) dev[i] = std::fabs(d[i] - m);
  double sigma = 1.4826 * median(dev);
  if (sigma <= 0) {
    // Coarsely quantised signals can have a zero MAD: fall back to the plain difference variance.
    double sum = 0;
    for (double x : d) sum += (x - m) * (x - m);
    sigma = std::sqrt(sum / static_cast<double>(d.size()));
  }
  return sigma * sigma / 2.0;
}

std::map<int, ImuNoiseEstimate> estimateImuNoise(const std::map<int, EpochSeries>& series) {
  std::map<int, ImuNoiseEstimate> out;
  std::vector<int> ids;
  for (const auto& [id, s] : series) ids.push_back(id);
  const int n = static_cast<int>(ids.size());
  if (n == 0) return out;
  const std::size_t epochs = series.begin()->second.available.size();
  std::vector<std::size_t> common;  // epochs where every IMU is usable
  for (std::size_t k = 0; k < epochs; ++k) {
    bool all = true;
    for (int id : ids) {
      const EpochSeries& s = series.at(id);
      all = all && s.available[k] && !s.stuck[k] && !s.saturated[k];
    }
    if (all) common.push_back(k);
  }
  // What first differences read of each IMU's variance, over the epochs each branch uses.
  std::vector<std::uint8_t> inCommon(epochs, 0);
  for (std::size_t k : common) inCommon[k] = 1;
  const bool own = n == 1 || common.size() < 10;
  Eigen::VectorXd c(n);
  for (int i = 0; i < n; ++i) {
    const EpochSeries& s = series.at(ids[i]);
    c[i] = differenceVarianceFactor(interpolationMix(s.fraction, own ? s.available : inCommon));
  }
  for (int sensor = 0; sensor < 2; ++sensor) {
    for (int axis = 0; axis < 3; ++axis) {
      auto value = [&](int id, std::size_t k) {
        const EpochSeries& s = series.at(id);
        return sensor == 0 ? s.gyro[k][axis] : s.accel[k][axis];
      };
      Eigen::VectorXd variance(n);
      if (own) {
        for (int i = 0; i < n; ++i) {
          std::vector<double> x;
          const EpochSeries& s = series.at(ids[i]);
          for (std::size_t k = 0; k < epochs; ++k)
            if (s.available[k]) x.push_back(value(ids[i], k));
          variance[i] = robustDifferenceVariance(x) / c[i];
        }
      } else if (n == 2) {
        std::vector<double> e;
        for (std::size_t k : common) e.push_back(value(ids[0], k) - value(ids[1], k));
        variance.setConstant(robustDifferenceVariance(e) / (c[0] + c[1]));
      } else {
        Eigen::VectorXd v(n);
        Eigen::MatrixXd a(n, n);
        for (int i = 0; i < n; ++i) {
          for (int j = 0; j < n; ++j) a(i, j) = i == j ? c[j] : c[j] / ((n - 1.0) * (n - 1.0));
          std::vector<double> e;
          e.reserve(common.size());
          for (std::size_t k : common) {
            double others = 0;
            for (int j = 0; j < n; ++j)
              if (j != i) others += value(ids[j], k);
            e.push_back(value(ids[i], k) - others / (n - 1));
          }
          v[i] = robustDifferenceVariance(e);
        }
        variance = a.fullPivLu().solve(v);
        // A negative solution means the residuals are not independent white noise (e.g. a
        // common-mode term); keep every IMU at no less than 5 % of the mean residual variance.
        const double floor = 0.05 * v.mean() / c.mean();
        for (int i = 0; i < n; ++i) variance[i] = std::max(variance[i], floor);
      }
      for (int i = 0; i < n; ++i) {
        ImuNoiseEstimate& e = out[ids[i]];
        (sensor == 0 ? e.gyroVariance : e.accelVariance)[axis] = std::max(variance[i], 1e-30);
      }
    }
  }
  return out;
}

}  // namespace slipguard::imu
