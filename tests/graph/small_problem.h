#pragma once
// A small nonlinear problem for the tests of graph/'s linear algebra (normal equations, sparse
// covariance): a position and an attitude (quaternion manifold) coupled by landmark sightings,
// ranges to two more points (one pair of them also ranged), priors, optional robust losses, and a
// constant block that the residuals touch.
#include "factors/attitude_prior_factor.h"

#include <ceres/ceres.h>

#include <Eigen/Geometry>

#include <random>

namespace slipguard::graph::test_problems {

// r = (R(q) a + p - z) / s: a point of the body seen at z, attitude and position coupled.
struct Landmark {
  Eigen::Vector3d a, z;
  double s;
  template <typename T>
  bool operator()(const T* p, const T* q, T* r) const {
    const Eigen::Quaternion<T> R(q[3], q[0], q[1], q[2]);
    const Eigen::Matrix<T, 3, 1> seen = R * a.cast<T>() + Eigen::Map<const Eigen::Matrix<T, 3, 1>>(p);
    for (int k = 0; k < 3; ++k) r[k] = (seen[k] - z[k]) / s;
    return true;
  }
};

// r = (|p - b| - d) / s: a range from p to b, two Euclidean blocks.
struct Range {
  double d, s;
  template <typename T>
  bool operator()(const T* p, const T* b, T* r) const {
    const Eigen::Matrix<T, 3, 1> diff = Eigen::Map<const Eigen::Matrix<T, 3, 1>>(p) - Eigen::Map<const Eigen::Matrix<T, 3, 1>>(b);
    r[0] = (diff.norm() - d) / s;
    return true;
  }
};

// r = (x - m) / s: a prior on a 3-vector.
struct Prior {
  Eigen::Vector3d m;
  double s;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = (x[k] - m[k]) / s;
    return true;
  }
};

struct Fixture {
  double p[3] = {1.0, -2.0, 0.5}, b1[3] = {10.0, 3.0, -1.0}, b2[3] = {-4.0, 8.0, 2.0}, fixed[3] = {0.0, 0.0, 9.0};
  double q[4];
  ceres::EigenQuaternionManifold manifold;
  ceres::Problem problem;
  static ceres::Problem::Options options() {
    ceres::Problem::Options o;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // the fixture's member
    return o;
  }
  explicit Fixture(bool robust) : problem(options()) {
    const Eigen::Quaterniond rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()));
    q[0] = rotation.x(), q[1] = rotation.y(), q[2] = rotation.z(), q[3] = rotation.w();
    // Measurements near the starting values (small residuals: the near-linear regime).
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    const Eigen::Vector3d at(p[0], p[1], p[2]);
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector3d a(n(rng), n(rng), n(rng));
      const Eigen::Vector3d z = rotation * a + at + 0.05 * Eigen::Vector3d(n(rng), n(rng), n(rng));
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Landmark, 3, 3, 4>(new Landmark{a, z, 0.05}),
                               robust ? new ceres::CauchyLoss(1.0) : nullptr, p, q);
    }
    auto distance = [](const double* x, const double* y) {
      return (Eigen::Map<const Eigen::Vector3d>(x) - Eigen::Map<const Eigen::Vector3d>(y)).norm();
    };
    for (double* other : {b1, b2, fixed})
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Range, 1, 3, 3>(new Range{distance(p, other) + 0.1 * n(rng), 0.1}),
                               robust ? new ceres::HuberLoss(2.0) : nullptr, p, other);
    problem.AddResidualBlock(factors::AttitudePriorFactor::Create(rotation, Eigen::Vector3d::Constant(0.3)), nullptr, q);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Range, 1, 3, 3>(new Range{distance(b1, b2) - 0.1, 0.2}),
                             nullptr, b1, b2);
    for (double* other : {b1, b2})  // else a rotation of both about p is free
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Prior, 3, 3>(
                                   new Prior{Eigen::Map<const Eigen::Vector3d>(other) + 0.3 * Eigen::Vector3d(n(rng), n(rng), n(rng)), 0.5}),
                               nullptr, other);
    problem.SetManifold(q, &manifold);
    problem.SetParameterBlockConstant(fixed);
  }
};

/// Ceres' minimum of `f`, to the last digit (tolerances 1e-16); returns its cost.
inline double solveToTheMinimum(Fixture& f) {
  ceres::Solver::Options o;
  o.function_tolerance = o.parameter_tolerance = o.gradient_tolerance = 1e-16;
  ceres::Solver::Summary s;
  ceres::Solve(o, &f.problem, &s);
  return s.final_cost;
}

/// `to` set beside `from` (the window's regime): p 2 cm, b1 -2 cm, b2 1 cm on every axis, the
/// attitude turned 0.01 rad about its z axis.
inline void placeBeside(const Fixture& from, Fixture& to) {
  for (int k = 0; k < 3; ++k) to.p[k] = from.p[k] + 0.02, to.b1[k] = from.b1[k] - 0.02, to.b2[k] = from.b2[k] + 0.01;
  const Eigen::Quaterniond turned = Eigen::Quaterniond(from.q[3], from.q[0], from.q[1], from.q[2]) *
                                    Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()));
  to.q[0] = turned.x(), to.q[1] = turned.y(), to.q[2] = turned.z(), to.q[3] = turned.w();
}

}  // namespace slipguard::graph::test_problems
