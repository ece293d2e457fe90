// Schur-complement marginalisation against the full solve:
// - a linear-Gaussian chain of 3-D states (priors, relative measurements, loop closures):
//   marginalising the first states, in one step or in two with a solve between, gives the full
//   solve's estimate and marginal covariance of the kept states;
// - a nonlinear chain of poses (position + EigenQuaternionManifold attitude, relative poses,
//   ranges): linearised at the full optimum the reduced problem returns that optimum and its
//   covariance from elsewhere; linearised off the truth by eps the error is O(eps^2) (a wrong
//   tangent difference or Jacobian would make it O(eps));
// - a gauge freedom (relative measurements only) and a marginalised direction no residual sees:
//   no NaN, the prior has the rank of the information, and the result still equals the full one;
// - bad calls are refused.
#include "slipguard/graph/marginalization.h"

#include "factors/attitude_prior_factor.h"
#include "factors/prior_factor.h"
#include "factors/rotation_math.h"
#include "slipguard/core/error.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

namespace slipguard::graph {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// r = S (xj - xi - z): a linear relative measurement of dimension D.
template <int D>
struct Relative {
  Eigen::Matrix<double, D, 1> z;
  Eigen::Matrix<double, D, D> S;
  template <typename T>
  bool operator()(const T* xi, const T* xj, T* r) const {
    using V = Eigen::Matrix<T, D, 1>;
    Eigen::Map<V> residual(r);
    residual = S.template cast<T>() * (Eigen::Map<const V>(xj) - Eigen::Map<const V>(xi) - z.template cast<T>());
    return true;
  }
  static ceres::CostFunction* create(const Eigen::Matrix<double, D, 1>& z, const Eigen::Matrix<double, D, D>& S) {
    return new ceres::AutoDiffCostFunction<Relative, D, D, D>(new Relative{z, S});
  }
};

// Gauss-Newton steps on all the free blocks: LM stops where it can no longer measure a cost
// decrease (~sqrt(eps cost / H), ~1e-9 here); a Newton step on the gradient goes to rounding.
void polish(ceres::Problem& problem, int steps) {
  std::vector<double*> all, free;
  problem.GetParameterBlocks(&all);
  for (double* b : all)
    if (!problem.IsParameterBlockConstant(b)) free.push_back(b);
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = free;
  for (int step = 0; step < steps; ++step) {
    std::vector<double> r;
    ceres::CRSMatrix crs;
    ASSERT_TRUE(problem.Evaluate(evaluate, nullptr, &r, nullptr, &crs));
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int i = 0; i < crs.num_rows; ++i)
      for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
    const Eigen::VectorXd delta =
        J.colPivHouseholderQr().solve(-Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size())));
    int offset = 0;
    for (double* b : free) {
      const int ambient = problem.ParameterBlockSize(b), tangent = problem.ParameterBlockTangentSize(b);
      std::vector<double> x(b, b + ambient);
      if (const ceres::Manifold* m = problem.GetManifold(b))
        m->Plus(x.data(), delta.data() + offset, b);
      else
        for (int i = 0; i < ambient; ++i) b[i] += delta[offset + i];
      offset += tangent;
    }
  }
}

void solve(ceres::Problem& problem) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = options.gradient_tolerance = options.parameter_tolerance = 1e-20;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  polish(problem, 3);
}

// The joint covariance of `blocks` in their tangent spaces.
Eigen::MatrixXd covariance(ceres::Problem& problem, const std::vector<const double*>& blocks) {
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance cov(options);
  std::vector<std::pair<const double*, const double*>> pairs;
  int n = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    n += problem.ParameterBlockTangentSize(blocks[i]);
    for (std::size_t j = i; j < blocks.size(); ++j) pairs.emplace_back(blocks[i], blocks[j]);
  }
  RowMajor C = RowMajor::Constant(n, n, std::nan(""));
  EXPECT_TRUE(cov.Compute(pairs, &problem));
  EXPECT_TRUE(cov.GetCovarianceMatrixInTangentSpace(blocks, C.data()));
  return C;
}

double relativeDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& reference) {
  return (a - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff();
}

// Marginalises `blocks` out of `problem` and puts the prior in their place.
MarginalizationPrior marginalizeAndReplace(ceres::Problem& problem, const std::vector<double*>& blocks) {
  const MarginalizationPrior prior = marginalize(problem, blocks, residualBlocksTouching(problem, blocks));
  for (double* b : blocks) problem.RemoveParameterBlock(b);
  addPrior(problem, prior);
  return prior;
}

// ---- linear-Gaussian chain -----------------------------------------------------------------

constexpr int kStates = 10;

struct LinearChain {
  std::vector<Eigen::Vector3d> x = std::vector<Eigen::Vector3d>(kStates);
  ceres::Problem problem;
};

// A prior on x0, relative measurements between neighbours, position fixes on x3 and x7, loop
// closures 2-6 and 1-8; correlated sqrt informations; started away from the optimum.
void build(LinearChain& c) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  auto noise = [&](double sigma) -> Eigen::Vector3d { return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * sigma; };
  std::vector<Eigen::Vector3d> truth(kStates);
  for (int i = 0; i < kStates; ++i) truth[i] = Eigen::Vector3d(2.0 * i, 0.5 * i * i, std::sin(i));
  for (int i = 0; i < kStates; ++i) c.x[i] = truth[i] + noise(3.0);
  auto relative = [&](int i, int j, double sigma) {
    Eigen::Matrix3d S;
    S << 1.0, 0.0, 0.0, 0.3 * std::cos(i), 1.0, 0.0, -0.2, 0.1 * j, 1.5;
    c.problem.AddResidualBlock(Relative<3>::create(truth[j] - truth[i] + noise(sigma), S / sigma), nullptr,
                               c.x[i].data(), c.x[j].data());
  };
  auto fix = [&](int i, double sigma) {
    c.problem.AddResidualBlock(new factors::PriorFactor(truth[i] + noise(sigma), Eigen::Matrix3d::Identity() / sigma),
                               nullptr, c.x[i].data());
  };
  fix(0, 0.5);
  for (int i = 0; i + 1 < kStates; ++i) relative(i, i + 1, 0.1);
  fix(3, 0.2);
  fix(7, 0.2);
  relative(2, 6, 0.3);
  relative(1, 8, 0.5);
}

std::vector<const double*> keptFrom(LinearChain& c, int first) {
  std::vector<const double*> kept;
  for (int i = first; i < kStates; ++i) kept.push_back(c.x[i].data());
  return kept;
}

Eigen::VectorXd stacked(const std::vector<Eigen::Vector3d>& x, int first) {
  Eigen::VectorXd v(3 * (kStates - first));
  for (int i = first; i < kStates; ++i) v.segment<3>(3 * (i - first)) = x[i];
  return v;
}

TEST(Marginalization, LinearChainEqualsFullSolve) {
  constexpr int k = 4;
  LinearChain full;
  build(full);
  solve(full.problem);
  const Eigen::MatrixXd fullCovariance = covariance(full.problem, keptFrom(full, k));

  LinearChain reduced;
  build(reduced);
  std::vector<double*> gone;
  for (int i = 0; i < k; ++i) gone.push_back(reduced.x[i].data());
  const MarginalizationPrior prior = marginalizeAndReplace(reduced.problem, gone);
  // The prior is on the blocks the marginalised ones were tied to, at full rank.
  EXPECT_EQ(prior.keptBlocks, (std::vector<double*>{reduced.x[4].data(), reduced.x[6].data(), reduced.x[8].data()}));
  EXPECT_EQ(prior.J0.rows(), 9);
  EXPECT_EQ(prior.marginalizedRank, 12);
  solve(reduced.problem);

  const double estimate = relativeDifference(stacked(reduced.x, k), stacked(full.x, k));
  const double cov = relativeDifference(covariance(reduced.problem, keptFrom(reduced, k)), fullCovariance);
  std::printf("[ measured ] linear chain, 4 of 10 marginalised: estimate %.2e, covariance %.2e (relative)\n",
              estimate, cov);
  EXPECT_LT(estimate, 1e-9);
  EXPECT_LT(cov, 1e-9);
}

TEST(Marginalization, TwoStepsWithASolveBetweenEqualOne) {
  // The sliding window's case: the second marginalisation folds in the first prior, at the
  // estimate of a solve in between.
  constexpr int k = 4;
  LinearChain full;
  build(full);
  solve(full.problem);
  LinearChain reduced;
  build(reduced);
  marginalizeAndReplace(reduced.problem, {reduced.x[0].data(), reduced.x[1].data()});
  solve(reduced.problem);
  const MarginalizationPrior second = marginalizeAndReplace(reduced.problem, {reduced.x[2].data(), reduced.x[3].data()});
  EXPECT_EQ(second.keptBlocks.size(), 3u);  // x8 from the first prior, x6, x4
  solve(reduced.problem);
  const double estimate = relativeDifference(stacked(reduced.x, k), stacked(full.x, k));
  const double cov =
      relativeDifference(covariance(reduced.problem, keptFrom(reduced, k)), covariance(full.problem, keptFrom(full, k)));
  std::printf("[ measured ] linear chain, 2 + 2 of 10 marginalised: estimate %.2e, covariance %.2e (relative)\n",
              estimate, cov);
  EXPECT_LT(estimate, 1e-9);
  EXPECT_LT(cov, 1e-9);
}
// ---- nonlinear chain of poses --------------------------------------------------------------

constexpr int kPoses = 8;

Eigen::Quaterniond fromCoeffs(const Eigen::Vector4d& c) {
  Eigen::Quaterniond q;
  q.coeffs() = c;
  return q;
}

// Relative pose, in the body axes of pose i: [R_i^T (p_j - p_i) - z_p] / sigma_p and
// Log(z_q^-1 q_i^-1 q_j) / sigma_q.
struct RelativePose {
  Eigen::Vector3d zp;
  Eigen::Quaterniond zq;
  double sigmaP, sigmaQ;
  template <typename T>
  bool operator()(const T* pi, const T* qi, const T* pj, const T* qj, T* r) const {
    using V3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Quaternion<T> Qi(qi[3], qi[0], qi[1], qi[2]), Qj(qj[3], qj[0], qj[1], qj[2]);
    const V3 dp = Qi.conjugate() * (Eigen::Map<const V3>(pj) - Eigen::Map<const V3>(pi));
    Eigen::Map<V3> position(r), attitude(r + 3);
    position = (dp - zp.cast<T>()) / T(sigmaP);
    attitude = factors::autodiffQuaternionLog<T>(zq.conjugate().cast<T>() * Qi.conjugate() * Qj) / T(sigmaQ);
    return true;
  }
};

// |p - beacon| - z, over sigma.
struct Range {
  Eigen::Vector3d beacon;
  double z, sigma;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = ((Eigen::Map<const Eigen::Matrix<T, 3, 1>>(p) - beacon.cast<T>()).norm() - T(z)) / T(sigma);
    return true;
  }
};

struct PoseChain {
  std::vector<Eigen::Vector3d> p = std::vector<Eigen::Vector3d>(kPoses);
  std::vector<Eigen::Vector4d> q = std::vector<Eigen::Vector4d>(kPoses);  // x y z w
  std::vector<Eigen::Vector3d> truthP = std::vector<Eigen::Vector3d>(kPoses);
  std::vector<Eigen::Quaterniond> truthQ = std::vector<Eigen::Quaterniond>(kPoses);
  ceres::Problem problem;
};

Eigen::Quaterniond exp(const Eigen::Vector3d& phi) { return factors::autodiffQuaternionExp<double>(phi); }

// Priors on pose 0, relative poses between neighbours and 1-5, two ranges per pose to four
// beacons. noise = false: exact measurements (the optimum is the truth). Started at the truth.
void build(PoseChain& c, bool noise) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  auto n3 = [&](double sigma) -> Eigen::Vector3d {
    if (!noise) return Eigen::Vector3d::Zero().eval();
    return (Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * sigma).eval();
  };
  for (int i = 0; i < kPoses; ++i) {
    c.truthP[i] = Eigen::Vector3d(3.0 * i, 2.0 * std::sin(0.5 * i), 0.2 * i);
    c.truthQ[i] = exp(Eigen::Vector3d(0.05 * std::cos(i), 0.1 * std::sin(0.7 * i), 0.4 * i));
    c.p[i] = c.truthP[i];
    c.q[i] = c.truthQ[i].coeffs();
  }
  const double sigmaP = 0.1, sigmaQ = 0.01, sigmaRange = 0.05;
  c.problem.AddResidualBlock(new factors::PriorFactor(c.truthP[0] + n3(0.5), Eigen::Matrix3d::Identity() / 0.5),
                             nullptr, c.p[0].data());
  c.problem.AddResidualBlock(
      factors::AttitudePriorFactor::Create(exp(n3(0.05)) * c.truthQ[0], Eigen::Vector3d::Constant(0.05)), nullptr,
      c.q[0].data());
  auto relative = [&](int i, int j) {
    const Eigen::Vector3d zp = c.truthQ[i].conjugate() * (c.truthP[j] - c.truthP[i]) + n3(sigmaP);
    const Eigen::Quaterniond zq = c.truthQ[i].conjugate() * c.truthQ[j] * exp(n3(sigmaQ));
    c.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RelativePose, 6, 3, 4, 3, 4>(
                                   new RelativePose{zp, zq, sigmaP, sigmaQ}),
                               nullptr, c.p[i].data(), c.q[i].data(), c.p[j].data(), c.q[j].data());
  };
  for (int i = 0; i + 1 < kPoses; ++i) relative(i, i + 1);
  relative(1, 5);
  const Eigen::Vector3d beacons[] = {{0.0, 20.0, 5.0}, {25.0, -15.0, 0.0}, {10.0, 5.0, 30.0}, {-10.0, -5.0, -2.0}};
  for (int i = 0; i < kPoses; ++i)
    for (const int b : {i % 4, (i + 1) % 4}) {
      const double z = (c.truthP[i] - beacons[b]).norm() + (noise ? normal(rng) * sigmaRange : 0.0);
      c.problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<Range, 1, 3>(new Range{beacons[b], z, sigmaRange}), nullptr, c.p[i].data());
    }
  for (auto& q : c.q) c.problem.SetManifold(q.data(), new ceres::EigenQuaternionManifold);
}

// Moves pose i by eps along fixed, different directions (the attitude on the left, as the manifold).
void perturb(PoseChain& c, int i, double eps) {
  c.p[i] += eps * Eigen::Vector3d(1.0 + i, -2.0, 0.5 * i);
  c.q[i] = (exp(eps * Eigen::Vector3d(0.3, 1.0 - 0.2 * i, -0.5)) * fromCoeffs(c.q[i])).coeffs();
}

std::vector<double*> firstPoses(PoseChain& c, int k) {
  std::vector<double*> gone;
  for (int i = 0; i < k; ++i) gone.push_back(c.p[i].data()), gone.push_back(c.q[i].data());
  return gone;
}

std::vector<const double*> posesFrom(PoseChain& c, int first) {
  std::vector<const double*> kept;
  for (int i = first; i < kPoses; ++i) kept.push_back(c.p[i].data()), kept.push_back(c.q[i].data());
  return kept;
}

// Largest position (m) and attitude (rad) difference of poses first.. between a and b.
std::pair<double, double> poseDifference(const PoseChain& a, const std::vector<Eigen::Vector3d>& p,
                                         const std::vector<Eigen::Quaterniond>& q, int first) {
  double dp = 0.0, dq = 0.0;
  for (int i = first; i < kPoses; ++i) {
    dp = std::max(dp, (a.p[i] - p[i]).norm());
    dq = std::max(dq, fromCoeffs(a.q[i]).angularDistance(q[i]));
  }
  return {dp, dq};
}

TEST(Marginalization, NonlinearAtTheOptimumReturnsTheFullSolve) {
  constexpr int k = 3;
  PoseChain full;
  build(full, true);
  for (int i = 0; i < kPoses; ++i) perturb(full, i, 0.05);
  solve(full.problem);
  const Eigen::MatrixXd fullCovariance = covariance(full.problem, posesFrom(full, k));
  std::vector<Eigen::Quaterniond> fullQ;
  for (const auto& q : full.q) fullQ.push_back(fromCoeffs(q));

  // Linearised at the full optimum, solved from elsewhere.
  PoseChain reduced;
  build(reduced, true);
  reduced.p = full.p;
  reduced.q = full.q;
  const MarginalizationPrior prior = marginalizeAndReplace(reduced.problem, firstPoses(reduced, k));
  ASSERT_EQ(prior.blocks.size(), 4u);  // p3, q3 and p5, q5 (the 1-5 closure)
  EXPECT_EQ(prior.blocks[1].kind, factors::MarginalizationPriorFactor::Kind::kEigenQuaternion);
  EXPECT_EQ(prior.J0.rows(), 12);
  for (int i = k; i < kPoses; ++i) perturb(reduced, i, 0.05);
  solve(reduced.problem);

  const auto [dp, dq] = poseDifference(reduced, full.p, fullQ, k);
  const double cov = relativeDifference(covariance(reduced.problem, posesFrom(reduced, k)), fullCovariance);
  std::printf("[ measured ] pose chain at the optimum: position %.2e m, attitude %.2e rad, covariance %.2e\n", dp,
              dq, cov);
  EXPECT_LT(dp, 1e-9);
  EXPECT_LT(dq, 1e-9);
  EXPECT_LT(cov, 1e-9);
}

TEST(Marginalization, NonlinearOffTheOptimumErrsToSecondOrder) {
  // Exact measurements: the full optimum is the truth. Linearised at truth + eps, the prior's
  // first-order model makes the reduced optimum miss it by O(eps^2).
  constexpr int k = 3;
  double errors[2];
  const double eps[2] = {1e-2, 1e-3};
  for (int e = 0; e < 2; ++e) {
    PoseChain reduced;
    build(reduced, false);
    for (int i = 0; i < kPoses; ++i) perturb(reduced, i, eps[e]);
    marginalizeAndReplace(reduced.problem, firstPoses(reduced, k));
    solve(reduced.problem);
    const auto [dp, dq] = poseDifference(reduced, reduced.truthP, reduced.truthQ, k);
    errors[e] = std::max(dp / 0.1, dq / 0.01);  // in units of the measurement sigmas
  }
  std::printf("[ measured ] pose chain off the optimum: error %.2e at eps 1e-2, %.2e at eps 1e-3 (ratio %.1f)\n",
              errors[0], errors[1], errors[0] / errors[1]);
  EXPECT_GT(errors[0], 1e-6);        // it does move: the test can tell first from second order
  EXPECT_LT(errors[1], 0.03 * errors[0]);  // second order: 0.01; first order would be 0.1
}
// ---- gauge freedom and an unobserved marginalised direction --------------------------------

// (n . (l - x) - z) / sigma: one axis of a 2-D offset.
struct OneAxis {
  Eigen::Vector2d n;
  double z, sigma;
  template <typename T>
  bool operator()(const T* x, const T* l, T* r) const {
    r[0] = (T(n[0]) * (l[0] - x[0]) + T(n[1]) * (l[1] - x[1]) - T(z)) / T(sigma);
    return true;
  }
};

struct GaugeChain {
  std::vector<Eigen::Vector2d> y = std::vector<Eigen::Vector2d>(kStates);
  Eigen::Vector2d landmark;
  ceres::Problem problem;
};

// Relative measurements only (a 2-D translation gauge), a closure 1-5, and a landmark seen from
// y1 along one direction only (its other direction unobserved).
void build(GaugeChain& c) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  auto noise = [&](double sigma) -> Eigen::Vector2d { return Eigen::Vector2d(normal(rng), normal(rng)) * sigma; };
  std::vector<Eigen::Vector2d> truth(kStates);
  for (int i = 0; i < kStates; ++i) truth[i] = Eigen::Vector2d(i, std::cos(i));
  for (int i = 0; i < kStates; ++i) c.y[i] = truth[i] + noise(1.0);
  const Eigen::Vector2d landmarkTruth(4.0, 3.0);
  c.landmark = landmarkTruth + noise(1.0);
  auto relative = [&](int i, int j) {
    c.problem.AddResidualBlock(Relative<2>::create(truth[j] - truth[i] + noise(0.1), Eigen::Matrix2d::Identity() / 0.1),
                               nullptr, c.y[i].data(), c.y[j].data());
  };
  for (int i = 0; i + 1 < kStates; ++i) relative(i, i + 1);
  relative(1, 5);
  const Eigen::Vector2d n(0.6, 0.8);
  c.problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<OneAxis, 1, 2, 2>(new OneAxis{n, n.dot(landmarkTruth - truth[1]) + 0.01, 0.05}),
      nullptr, c.y[1].data(), c.landmark.data());
}

TEST(Marginalization, GaugeFreedomAndUnobservedDirectionWithoutNan) {
  constexpr int k = 3;
  // Full: the gauge held by y9, the landmark's unobserved direction removed by holding its y.
  GaugeChain full;
  build(full);
  full.problem.SetParameterBlockConstant(full.y[kStates - 1].data());
  full.problem.SetManifold(full.landmark.data(), new ceres::SubsetManifold(2, {1}));
  solve(full.problem);
  std::vector<const double*> keptFull, keptReduced;
  for (int i = k; i + 1 < kStates; ++i) keptFull.push_back(full.y[i].data());

  // Reduced: y0..y2 and the landmark marginalised with the gauge and the unobserved direction
  // still free (Hmm singular, H* of rank 2 on y3, y5), then the same gauge.
  GaugeChain reduced;
  build(reduced);
  std::vector<double*> gone{reduced.landmark.data()};
  for (int i = 0; i < k; ++i) gone.push_back(reduced.y[i].data());
  const MarginalizationPrior prior = marginalizeAndReplace(reduced.problem, gone);
  EXPECT_EQ(prior.marginalizedTangentSize, 8);
  EXPECT_EQ(prior.marginalizedRank, 7);
  EXPECT_EQ(prior.keptBlocks.size(), 2u);
  EXPECT_EQ(prior.J0.rows(), 2);  // the relative information between y3 and y5 only
  EXPECT_TRUE(prior.J0.allFinite());
  EXPECT_TRUE(prior.r0.allFinite());
  reduced.problem.SetParameterBlockConstant(reduced.y[kStates - 1].data());
  solve(reduced.problem);
  for (int i = k; i + 1 < kStates; ++i) keptReduced.push_back(reduced.y[i].data());

  double estimate = 0.0, scale = 0.0;
  for (int i = k; i < kStates; ++i) {
    ASSERT_TRUE(reduced.y[i].allFinite());
    estimate = std::max(estimate, (reduced.y[i] - full.y[i]).cwiseAbs().maxCoeff());
    scale = std::max(scale, full.y[i].cwiseAbs().maxCoeff());
  }
  const double cov =
      relativeDifference(covariance(reduced.problem, keptReduced), covariance(full.problem, keptFull));
  std::printf("[ measured ] gauge chain: estimate %.2e, covariance %.2e (relative)\n", estimate / scale, cov);
  EXPECT_LT(estimate / scale, 1e-9);
  EXPECT_LT(cov, 1e-9);
}

// ---- bad calls -----------------------------------------------------------------------------

TEST(Marginalization, RefusesAnIncompleteOrPaddedResidualList) {
  LinearChain c;
  build(c);
  std::vector<double*> gone{c.x[0].data(), c.x[1].data()};
  std::vector<ceres::ResidualBlockId> touching = residualBlocksTouching(c.problem, gone);
  ASSERT_EQ(touching.size(), 4u);  // prior on x0, 0-1, 1-2, 1-8
  std::vector<ceres::ResidualBlockId> missing(touching.begin() + 1, touching.end());
  EXPECT_THROW(marginalize(c.problem, gone, missing), Error);
  std::vector<ceres::ResidualBlockId> padded = touching;
  padded.push_back(residualBlocksTouching(c.problem, {c.x[9].data()}).front());
  EXPECT_THROW(marginalize(c.problem, gone, padded), Error);
  std::vector<ceres::ResidualBlockId> twice = touching;
  twice.push_back(touching.front());
  EXPECT_THROW(marginalize(c.problem, gone, twice), Error);
  double stranger[3] = {0.0, 0.0, 0.0};
  EXPECT_THROW(marginalize(c.problem, {stranger}, {}), Error);
  EXPECT_THROW(marginalize(c.problem, {gone[0], gone[0]}, touching), Error);
}

TEST(Marginalization, RefusesAnotherManifoldOnAKeptBlock) {
  LinearChain c;
  build(c);
  c.problem.SetManifold(c.x[1].data(), new ceres::SubsetManifold(3, {2}));
  const std::vector<double*> gone{c.x[0].data()};
  EXPECT_THROW(marginalize(c.problem, gone, residualBlocksTouching(c.problem, gone)), Error);
}

TEST(Marginalization, ABlockSeenOnlyByItsOwnPriorLeavesNoPrior) {
  ceres::Problem problem;
  Eigen::Vector3d x(1.0, 2.0, 3.0);
  problem.AddResidualBlock(new factors::PriorFactor(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()), nullptr,
                           x.data());
  const MarginalizationPrior prior = marginalize(problem, {x.data()}, residualBlocksTouching(problem, {x.data()}));
  EXPECT_TRUE(prior.keptBlocks.empty());
  EXPECT_TRUE(prior.empty());
  EXPECT_EQ(prior.marginalizedRank, 3);
  EXPECT_EQ(addPrior(problem, prior), nullptr);
  EXPECT_THROW(prior.createFactor(), Error);
}

}  // namespace
}  // namespace slipguard::graph
