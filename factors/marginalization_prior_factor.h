#pragma once
// Linear prior that a Schur complement leaves on the kept parameter blocks when others are
// marginalised (how J0 and r0 are made: slipguard/graph/marginalization.h).
//
// Error:     dx = x ⊟ x0, stacked over the blocks, each in its tangent space:
//              Euclidean block:  x - x0
//              quaternion block: Minus(q, q0) of ceres::EigenQuaternionManifold = to_delta(q q0^-1),
//                                to_delta([w, u]) = u/|u| atan2(|u|, w): HALF the rotation vector
//                                of the rotation applied on the left (ECEF side), as Plus(q0, d) =
//                                [cos|d|, sin|d| d/|d|] q0 perturbs it.
// Residual:  r = J0 dx + r0
//
// J0 and r0 were evaluated once, at x0, and stay fixed (first-estimate Jacobians): the prior keeps
// the information it had when the states left, however the kept estimates move afterwards, so it
// never gains information in directions the data did not observe. The residual has rank(J0) rows.
//
// Quaternion blocks: Eigen order (x, y, z, w), ceres::EigenQuaternionManifold. q q0^-1 is taken with
// w >= 0 (q and -q are one rotation), so the difference is continuous for rotations below pi.
// Jacobians are analytic with respect to the ambient parameters; to_delta is invariant to the scale
// of q, so the radial direction of a quaternion block has zero derivative.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ceres/cost_function.h>

#include <vector>

namespace slipguard::factors {

class MarginalizationPriorFactor : public ceres::CostFunction {
 public:
  enum class Kind { kEuclidean, kEigenQuaternion };

  struct Block {
    Kind kind = Kind::kEuclidean;
    Eigen::VectorXd x0;  // linearisation point, ambient (a quaternion block: 4, x y z w, unit)
  };

  /// J0: rows x (sum of tangent sizes), r0: rows, rows >= 1, all finite; a quaternion x0 unit
  /// to 1e-6 (it is normalised). Throws slipguard::Error otherwise.
  MarginalizationPriorFactor(std::vector<Block> blocks, const Eigen::MatrixXd& J0, const Eigen::VectorXd& r0);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  /// dx = x ⊟ x0 at these parameters (tangent, stacked as J0's columns).
  Eigen::VectorXd tangentDifference(double const* const* parameters) const;

  static int tangentSize(Kind kind, Eigen::Index ambientSize) {
    return kind == Kind::kEigenQuaternion ? 3 : static_cast<int>(ambientSize);
  }

  const std::vector<Block>& blocks() const { return blocks_; }
  const Eigen::MatrixXd& J0() const { return J0_; }
  const Eigen::VectorXd& r0() const { return r0_; }

 private:
  std::vector<Block> blocks_;
  std::vector<int> tangentOffsets_;
  std::vector<Eigen::Matrix4d> rightByInverseX0_;  // p = q q0^-1 = M q (coefficient order), per block
  Eigen::MatrixXd J0_;
  Eigen::VectorXd r0_;
};

}  // namespace slipguard::factors
