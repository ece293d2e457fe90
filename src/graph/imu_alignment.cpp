#include "slipguard/graph/imu_alignment.h"

#include "slipguard/core/earth.h"
#include "slipguard/core/error.h"
#include "slipguard/core/rotations.h"

#include <Eigen/SVD>

namespace slipguard::graph {
namespace {

// Body rotation from epoch 0 (dR) at every epoch, and the rotated specific-force integral b_k
// of every interval, with the gyro bias removed.
struct GyroPropagation {
  std::vector<Eigen::Quaterniond> dR;
  std::vector<Eigen::Vector3d> b;  // b[k] over [k, k+1]
};

GyroPropagation propagate(const ImuSession& imu, const Session& session, const ins::ImuBias& bias) {
  GyroPropagation g;
  const auto& epochs = session.epochs;
  g.dR.assign(epochs.size(), Eigen::Quaterniond::Identity());
  g.b.assign(epochs.size(), Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k + 1 < epochs.size(); ++k) {
    const ins::ImuPreintegration p = ins::preintegrate(imu.samplesOver(epochs[k].time, epochs[k + 1].time), epochs[k].time, epochs[k + 1].time, bias, {});
    g.b[k] = g.dR[k] * p.deltaVelocity();
    g.dR[k + 1] = (g.dR[k] * p.deltaRotation()).normalized();
  }
  return g;
}

// Wahba: the rotation C minimising sum |a_k - C b_k|^2.
Eigen::Matrix3d wahba(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < a.size(); ++k) B += a[k] * b[k].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

}  // namespace

ImuAlignment alignImu(const ImuSession& imu, const Session& session, const ImuAlignmentOptions& options) {
  const auto& epochs = session.epochs;
  ImuAlignment out;
  const Eigen::Vector3d w_ie = earthRotationEcef();
  const GpsTime t0 = epochs.front().time;

  // Static start: the leading epochs whose GNSS speed stays below staticSpeed.
  std::size_t staticEnd = 0;
  while (staticEnd < epochs.size() && epochs[staticEnd].velocityValid &&
         epochs[staticEnd].sppVelocity.norm() < options.staticSpeed)
    ++staticEnd;
  out.staticSeconds = staticEnd > 0 ? epochs[staticEnd - 1].time - t0 : 0.0;
  out.staticStart = out.staticSeconds >= options.minStaticS;

  // The intervals of the window, and their ECEF velocity changes a_k.
  std::vector<std::size_t> used;
  std::vector<Eigen::Vector3d> a;
  double excitation = 0.0;
  for (std::size_t k = 0; k + 1 < epochs.size(); ++k) {
    const double age = epochs[k].time - t0;
    if (age > options.maxWindowS || excitation >= options.headingExcitation) break;
    const SessionEpoch &e0 = epochs[k], &e1 = epochs[k + 1];
    if (!e0.velocityValid || !e1.velocityValid) continue;
    const double dt = e1.time - e0.time;
    const Eigen::Vector3d g = normalGravityEcef(e0.sppPosition);
    const Eigen::Vector3d dv = e1.sppVelocity - e0.sppVelocity;
    const Eigen::Vector3d vMean = 0.5 * (e0.sppVelocity + e1.sppVelocity);
    const Eigen::Vector3d ak = quaternionExp(w_ie * age) * (dv - g * dt + 2.0 * w_ie.cross(vMean) * dt);
    const Eigen::Vector3d horizontal = dv - dv.dot(g.normalized()) * g.normalized();
    excitation += horizontal.squaredNorm();
    used.push_back(k);
    a.push_back(ak);
  }
  if (used.size() < 2)
    throw Error("IMU alignment: fewer than two GNSS epoch intervals with a Doppler velocity at the start of the IMU span");
  out.intervals = static_cast<int>(used.size());
  out.windowSeconds = epochs[used.back() + 1].time - t0;
  out.headingObserved = excitation >= options.headingExcitation;

  // Twice: the gyro bias of the static start needs the attitude (for the Earth rate in the body
  // frame), and the attitude is better with the bias removed.
  Eigen::Matrix3d C0 = Eigen::Matrix3d::Identity();
  for (int pass = 0; pass < 2; ++pass) {
    const GyroPropagation g = propagate(imu, session, out.bias);
    std::vector<Eigen::Vector3d> b;
    for (const std::size_t k : used) b.push_back(g.b[k]);
    C0 = wahba(a, b);
    out.attitude.resize(epochs.size());
    for (std::size_t k = 0; k < epochs.size(); ++k)
      out.attitude[k] = (quaternionExp(-w_ie * (epochs[k].time - t0)) * Eigen::Quaterniond(C0) * g.dR[k]).normalized();
    if (!out.staticStart || pass == 1) break;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& s : imu.samplesOver(t0, epochs[staticEnd - 1].time)) {
      if (s.t - t0 < 0.0) continue;
      if (s.t - epochs[staticEnd - 1].time > 0.0) break;
      sum += s.omega_ib_b;
      ++n;
    }
    if (n > 0) out.bias.head<3>() = sum / n - C0.transpose() * w_ie;
  }
  return out;
}

}  // namespace slipguard::graph
