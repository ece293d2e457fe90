#pragma once
// DD float-ambiguity covariances from a simulated short-baseline geometry, for the Monte-Carlo
// tests of integer fixing: the correlations of a real Q come from the geometry (every DD shares
// the baseline and the reference satellite), not from a random rotation.
//
// Kinematic short baseline (a rover, as the smoother's; no ionosphere or troposphere left),
// `satellites` in view above a 15 deg mask (uniform over the sky: sin(el) uniform), the highest
// the reference; `epochs` epochs `dt` s apart, satellites moving at up to 0.5 deg/min. Per epoch
// k and band, DD code and carrier (m):
//   P = G_k b_k + e_P,   L = G_k b_k + lambda N + e_L,   G_k row i = -(u_i - u_ref)^T,
// with undifferenced sigmas sigma^2 = a^2 + b^2 / sin^2(el) (a = b = 3 mm for the carrier, times
// `codeToPhase` for the code: RTKLIB's eratio), both receivers alike, so the DDs of one epoch
// have covariance diag(2 s_i^2) + 2 s_ref^2 1 1^T. Unknowns: a baseline b_k per epoch and the
// constant N = [N_band0 (m), N_band1 (m)]; Q = the inverse of the information on N left after
// eliminating each b_k (a static baseline would let 3 mm of white carrier noise alone fix N
// within minutes, which real data's multipath does not allow).
#include "slipguard/core/constants.h"

#include <Eigen/Dense>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace slipguard::gnss::test {

class SimulatedDdGeometry {
 public:
  SimulatedDdGeometry(int satellites, int bands, int epochs, double dt, std::mt19937_64& rng)
      : m_(satellites - 1), bands_(bands) {
    const double deg = 3.14159265358979323846 / 180.0, mask = 15.0 * deg;
    std::uniform_real_distribution<double> sinEl(std::sin(mask + 3.0 * deg), 1.0), az(0.0, 360.0 * deg),
        rate(-0.008 * deg, 0.008 * deg);
    std::vector<double> el0(satellites), az0(satellites), dEl(satellites), dAz(satellites);
    for (int i = 0; i < satellites; ++i) {
      el0[i] = std::asin(sinEl(rng));
      az0[i] = az(rng);
      dEl[i] = rate(rng);
      dAz[i] = rate(rng);
    }
    // The highest satellite first: it is the reference.
    int top = 0;
    for (int i = 1; i < satellites; ++i)
      if (el0[i] > el0[top]) top = i;
    std::swap(el0[0], el0[top]);
    std::swap(az0[0], az0[top]);
    for (int k = 0; k < epochs; ++k) {
      Eigen::MatrixXd los(satellites, 3);
      Eigen::VectorXd variance(satellites);
      for (int i = 0; i < satellites; ++i) {
        const double e = el0[i] + dEl[i] * k * dt, a = az0[i] + dAz[i] * k * dt;
        los.row(i) << std::cos(e) * std::sin(a), std::cos(e) * std::cos(a), std::sin(e);
        variance(i) = kPhaseA * kPhaseA + kPhaseB * kPhaseB / (std::sin(e) * std::sin(e));
      }
      Epoch epoch;
      epoch.G.resize(m_, 3);
      for (int i = 0; i < m_; ++i) epoch.G.row(i) = -(los.row(i + 1) - los.row(0));
      const Eigen::MatrixXd ddCovariance = 2.0 * Eigen::MatrixXd(variance.tail(m_).asDiagonal()) +
                                           2.0 * variance(0) * Eigen::MatrixXd::Ones(m_, m_);
      epoch.W = ddCovariance.inverse();
      epochs_.push_back(std::move(epoch));
    }
    for (int i = 0; bands_ == 2 && i < m_; ++i) pairs_.emplace_back(i, m_ + i);
  }

  int ambiguities() const { return bands_ * m_; }
  /// (L1, L2) index pairs of the same satellite pair, for resolveWideLaneFirst.
  const std::vector<std::pair<int, int>>& wideLanePairs() const { return pairs_; }

  /// The DD ambiguity covariance (cycles^2) with the code sigmas codeToPhase times the carrier's.
  Eigen::MatrixXd ambiguityCovariance(double codeToPhase) const {
    const int n = ambiguities();
    const double wavelengths[2] = {constants::kSpeedOfLight / constants::kFreqL1,
                                   constants::kSpeedOfLight / constants::kFreqL2};
    Eigen::MatrixXd info = Eigen::MatrixXd::Zero(n, n);
    for (const Epoch& epoch : epochs_) {
      // Normal equations of [b_k (3), N (n)] from this epoch's code and carrier, b_k eliminated.
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3 + n, 3 + n);
      for (int band = 0; band < bands_; ++band) {
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m_, 3 + n);
        A.leftCols(3) = epoch.G;
        H += A.transpose() * epoch.W * A / (codeToPhase * codeToPhase);
        A.block(0, 3 + band * m_, m_, m_) = wavelengths[band] * Eigen::MatrixXd::Identity(m_, m_);
        H += A.transpose() * epoch.W * A;
      }
      const Eigen::MatrixXd Hbb = H.topLeftCorner(3, 3), HbN = H.topRightCorner(3, n);
      info += H.bottomRightCorner(n, n) - HbN.transpose() * Hbb.ldlt().solve(HbN);
    }
    const Eigen::MatrixXd Q = info.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
    return 0.5 * (Q + Q.transpose());
  }

 private:
  static constexpr double kPhaseA = 0.003, kPhaseB = 0.003;  // m
  int m_, bands_;
  struct Epoch {
    Eigen::MatrixXd G, W;  // DD geometry (m x 3) and weight (m x m, carrier; the code's is W / ratio^2)
  };
  std::vector<Epoch> epochs_;
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace slipguard::gnss::test
