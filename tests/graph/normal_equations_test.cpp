// The dense normal equations built block by block against Ceres' own Problem::Evaluate (the CRS
// Jacobian, residuals and cost) on a small problem with a quaternion manifold, robust losses, a
// constant block and blocks listed out of the residuals' order; the step applied through the
// manifold; bad calls refused.
#include "slipguard/graph/normal_equations.h"

#include "factors/attitude_prior_factor.h"
#include "slipguard/core/error.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <random>

namespace slipguard::graph {
namespace {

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

TEST(NormalEquations, EqualCeresJacobianProducts) {
  for (const bool robust : {false, true}) {
    Fixture f(robust);
    // Columns in an order of our own (not the residuals'): b2, q, p, b1.
    const BlockLayout layout(f.problem, {f.b2, f.q, f.p, f.b1});
    EXPECT_EQ(layout.size, 3 + 3 + 3 + 3);
    const NormalEquations ne = normalEquations(f.problem, layout);

    ceres::Problem::EvaluateOptions o;
    o.parameter_blocks = layout.blocks;
    o.apply_loss_function = true;
    double cost = 0.0;
    std::vector<double> r;
    ceres::CRSMatrix crs;
    ASSERT_TRUE(f.problem.Evaluate(o, &cost, &r, nullptr, &crs));
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int i = 0; i < crs.num_rows; ++i)
      for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
    const Eigen::Map<const Eigen::VectorXd> residuals(r.data(), static_cast<Eigen::Index>(r.size()));
    const Eigen::MatrixXd H = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * residuals;
    EXPECT_NEAR(ne.cost, cost, 1e-12 * cost) << "robust " << robust;
    EXPECT_LT((ne.H - H).norm(), 1e-12 * H.norm()) << "robust " << robust;
    EXPECT_LT((ne.g - g).norm(), 1e-12 * g.norm()) << "robust " << robust;
    EXPECT_EQ((ne.H - ne.H.transpose()).norm(), 0.0);
  }
}

TEST(NormalEquations, BuilderFollowsTheValues) {
  Fixture f(true);
  const BlockLayout layout(f.problem, {f.p, f.q, f.b1, f.b2});
  const NormalEquationsBuilder builder(f.problem, layout);
  const double before = builder.build().cost;
  f.p[0] += 0.3;
  const NormalEquations moved = builder.build();
  EXPECT_NE(moved.cost, before);
  EXPECT_LT((moved.H - normalEquations(f.problem, layout).H).norm(), 1e-15 * moved.H.norm());
}

TEST(NormalEquations, GaussNewtonStepsThroughTheManifold) {
  // Ceres' minimum, then Gauss-Newton on these equations from 2 cm and 0.6 deg beside it (the
  // window's regime): back to the same minimum, the attitude a unit quaternion throughout.
  Fixture g(false);
  ceres::Solver::Options o;
  o.function_tolerance = o.parameter_tolerance = o.gradient_tolerance = 1e-16;
  ceres::Solver::Summary s;
  ceres::Solve(o, &g.problem, &s);
  Fixture f(false);
  for (int k = 0; k < 3; ++k) f.p[k] = g.p[k] + 0.02, f.b1[k] = g.b1[k] - 0.02, f.b2[k] = g.b2[k] + 0.01;
  const Eigen::Quaterniond turned = Eigen::Quaterniond(g.q[3], g.q[0], g.q[1], g.q[2]) *
                                    Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()));
  f.q[0] = turned.x(), f.q[1] = turned.y(), f.q[2] = turned.z(), f.q[3] = turned.w();
  const BlockLayout layout(f.problem, {f.p, f.q, f.b1, f.b2});
  for (int i = 0; i < 8; ++i) {
    const NormalEquations ne = normalEquations(f.problem, layout);
    applyStep(f.problem, layout, -ne.H.llt().solve(ne.g));
  }
  EXPECT_NEAR(Eigen::Vector4d(f.q[0], f.q[1], f.q[2], f.q[3]).norm(), 1.0, 1e-14);
  EXPECT_NEAR(normalEquations(f.problem, layout).cost, s.final_cost, 1e-12 * s.final_cost);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(f.p[k], g.p[k], 1e-9);
    EXPECT_NEAR(f.b1[k], g.b1[k], 1e-9);
  }
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(std::abs(f.q[k]), std::abs(g.q[k]), 1e-9);
}

TEST(NormalEquations, RefusesBlocksOutsideTheLayout) {
  Fixture f(false);
  EXPECT_THROW(BlockLayout(f.problem, {f.p, f.p}), Error);
  EXPECT_THROW(normalEquations(f.problem, BlockLayout(f.problem, {f.p, f.q, f.b1})), Error);  // b2 missing
}

}  // namespace
}  // namespace slipguard::graph
