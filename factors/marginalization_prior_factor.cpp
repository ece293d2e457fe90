#include "factors/marginalization_prior_factor.h"

#include "factors/factor_checks.h"

#include <cmath>
#include <string>
#include <utility>

namespace slipguard::factors {
namespace {

constexpr const char* kName = "MarginalizationPriorFactor";

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The 4x4 matrix M with (q c).coeffs() = M q.coeffs(): the product is linear in q, so its
// columns are the products of the basis quaternions with c.
Eigen::Matrix4d rightProductMatrix(const Eigen::Quaterniond& c) {
  Eigen::Matrix4d M;
  for (int i = 0; i < 4; ++i) {
    Eigen::Quaterniond e;
    e.coeffs() = Eigen::Vector4d::Unit(i);
    M.col(i) = (e * c).coeffs();
  }
  return M;
}

// d = to_delta(p) = u/|u| atan2(|u|, w) for p = (u, w) in coefficient order, and D = dd/dp (3x4).
// With n = |u|, theta = atan2(n, w), f = theta/n:
//   dd/du = f I + (df/dn / n) u u^T,   df/dn / n = (w/|p|^2 - f) / n^2,   dd/dw = -u / |p|^2.
// Near n = 0 the series f = 1/w - n^2/(3 w^3), df/dn / n = -2/(3 w^3) avoids 0/0 (needs w > 0).
void toDelta(const Eigen::Vector4d& p, Eigen::Vector3d& d, Eigen::Matrix<double, 3, 4>* D) {
  const Eigen::Vector3d u = p.head<3>();
  const double w = p[3];
  const double n2 = u.squaredNorm();
  const double n = std::sqrt(n2);
  double f, g;  // f = theta/n, g = (df/dn)/n
  if (n < 1e-6 * w) {
    f = 1.0 / w - n2 / (3.0 * w * w * w);
    g = -2.0 / (3.0 * w * w * w);
  } else {
    f = std::atan2(n, w) / n;
    g = (w / (n2 + w * w) - f) / n2;
  }
  d = f * u;
  if (D) {
    D->leftCols<3>() = f * Eigen::Matrix3d::Identity() + g * u * u.transpose();
    D->col(3) = -u / (n2 + w * w);
  }
}

}  // namespace

MarginalizationPriorFactor::MarginalizationPriorFactor(std::vector<Block> blocks, const Eigen::MatrixXd& J0,
                                                       const Eigen::VectorXd& r0)
    : blocks_(std::move(blocks)), J0_(J0), r0_(r0) {
  if (blocks_.empty()) throw Error(std::string(kName) + ": no parameter blocks");
  int tangent = 0;
  for (auto& b : blocks_) {
    if (b.x0.size() == 0 || !b.x0.allFinite())
      throw Error(std::string(kName) + ": a linearisation point is empty or not finite");
    if (b.kind == Kind::kEigenQuaternion) {
      if (b.x0.size() != 4 || std::abs(b.x0.norm() - 1.0) > 1e-6)
        throw Error(std::string(kName) + ": a quaternion linearisation point is not a unit 4-vector");
      b.x0.normalize();
      Eigen::Quaterniond q0;
      q0.coeffs() = b.x0;
      rightByInverseX0_.push_back(rightProductMatrix(q0.conjugate()));
    } else {
      rightByInverseX0_.push_back(Eigen::Matrix4d::Zero());  // unused for Euclidean blocks
    }
    tangentOffsets_.push_back(tangent);
    tangent += tangentSize(b.kind, b.x0.size());
  }
  if (J0_.rows() == 0 || J0_.cols() != tangent || r0_.size() != J0_.rows())
    throw Error(std::string(kName) + ": J0 is " + std::to_string(J0_.rows()) + "x" + std::to_string(J0_.cols()) +
                " and r0 has " + std::to_string(r0_.size()) + " rows, expected k x " + std::to_string(tangent) +
                " and k, k >= 1");
  if (!J0_.allFinite() || !r0_.allFinite()) throw Error(std::string(kName) + ": J0 or r0 is not finite");
  set_num_residuals(static_cast<int>(J0_.rows()));
  for (const auto& b : blocks_) mutable_parameter_block_sizes()->push_back(static_cast<int>(b.x0.size()));
}

Eigen::VectorXd MarginalizationPriorFactor::tangentDifference(double const* const* parameters) const {
  Eigen::VectorXd dx(J0_.cols());
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    const Eigen::Map<const Eigen::VectorXd> x(parameters[i], b.x0.size());
    if (b.kind == Kind::kEuclidean) {
      dx.segment(tangentOffsets_[i], b.x0.size()) = x - b.x0;
    } else {
      Eigen::Vector4d p = rightByInverseX0_[i] * x;
      if (p[3] < 0.0) p = -p;
      Eigen::Vector3d d;
      toDelta(p, d, nullptr);
      dx.segment<3>(tangentOffsets_[i]) = d;
    }
  }
  return dx;
}

bool MarginalizationPriorFactor::Evaluate(double const* const* parameters, double* residuals,
                                          double** jacobians) const {
  const Eigen::Index k = J0_.rows();
  Eigen::Map<Eigen::VectorXd>(residuals, k) = J0_ * tangentDifference(parameters) + r0_;
  if (!jacobians) return true;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    if (!jacobians[i]) continue;
    const Block& b = blocks_[i];
    const Eigen::Index n = b.x0.size();
    Eigen::Map<RowMajor> J(jacobians[i], k, n);
    if (b.kind == Kind::kEuclidean) {
      J = J0_.middleCols(tangentOffsets_[i], n);
      continue;
    }
    // dr/dq = J0_block * dd/dp * dp/dq, dp/dq = +-M (the sign that made w >= 0).
    const Eigen::Map<const Eigen::Vector4d> q(parameters[i]);
    Eigen::Vector4d p = rightByInverseX0_[i] * q;
    const double sign = p[3] < 0.0 ? -1.0 : 1.0;
    p *= sign;
    Eigen::Vector3d d;
    Eigen::Matrix<double, 3, 4> D;
    toDelta(p, d, &D);
    J = J0_.middleCols<3>(tangentOffsets_[i]) * (sign * D * rightByInverseX0_[i]);
  }
  return true;
}

}  // namespace slipguard::factors
