// ImuPreintegrationFactor: zero residual at the state the preintegration predicts (also for a
// bias away from the linearisation point, through the first-order correction), S P S^T = I,
// Jacobians of all seven blocks against numeric differences, bad input.
#include "factors/imu_preintegration_factor.h"

#include "jacobian_check.h"
#include "slipguard/core/earth.h"
#include "slipguard/core/error.h"
#include "slipguard/core/rotations.h"
#include "synthetic_geometry.h"

#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace slipguard::factors {
namespace {

using test::Blocks;
const GpsTime kT0 = GpsTime::fromCalendar(2024, 6, 24, 8, 0, 0.0);

// 1 s of 100 Hz samples of a turning, accelerating, vibrating vehicle (arbitrary but smooth).
std::shared_ptr<ins::ImuPreintegration> turningSecond(const ins::ImuBias& linearisation) {
  ins::PreintegrationNoise noise;
  noise.gyroWhite = Eigen::Vector3d(1.5e-4, 1.6e-4, 1.4e-4);
  noise.accelWhite = Eigen::Vector3d(1.5e-3, 1.7e-3, 2.0e-3);
  auto p = std::make_shared<ins::ImuPreintegration>(linearisation, noise);
  std::vector<ins::InertialSample> s;
  for (int k = 0; k <= 100; ++k) {
    const double t = k * 0.01;
    ins::InertialSample x;
    x.t = kT0 + t;
    x.omega_ib_b = Eigen::Vector3d(0.05 * std::sin(9.0 * t), 0.03 * std::cos(7.0 * t), 0.2 + 0.05 * t);
    x.f_b = Eigen::Vector3d(1.5 + 0.3 * std::sin(3.0 * t), 2.0 * 0.2 * 9.0, 9.81 + 0.2 * std::sin(11.0 * t));
    s.push_back(x);
  }
  for (std::size_t k = 1; k < s.size(); ++k) p->integrate(s[k - 1], s[k]);
  return p;
}

std::vector<double> quaternionBlock(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }
std::vector<double> vectorBlock(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

struct States {
  Eigen::Vector3d p_i, v_i, p_j, v_j;
  Eigen::Quaterniond q_i, q_j;
  ins::ImuBias b_i;
  Blocks blocks() const {
    return {vectorBlock(p_i), quaternionBlock(q_i), vectorBlock(v_i), vectorBlock(b_i),
            vectorBlock(p_j), quaternionBlock(q_j), vectorBlock(v_j)};
  }
};

States consistentStates(const ins::ImuPreintegration& pre, const ins::ImuBias& bias, const Eigen::Vector3d& g) {
  States s;
  s.p_i = test::roverPosition();
  s.v_i = Eigen::Vector3d(8.0, -5.0, 0.3);
  s.q_i = quaternionExp(Eigen::Vector3d(0.4, -1.1, 2.0));
  s.b_i = bias;
  const ins::PredictedState j = pre.predict(s.p_i, s.v_i, s.q_i, g, bias);
  s.p_j = j.p;
  s.v_j = j.v;
  s.q_j = j.q;
  return s;
}

TEST(ImuPreintegrationFactor, ZeroAtThePredictedStateAlsoForAShiftedBias) {
  ins::ImuBias lin;
  lin << 1e-3, -5e-4, 2e-4, 0.05, 0.02, -0.03;
  const auto pre = turningSecond(lin);
  const Eigen::Vector3d g = normalGravityEcef(test::roverPosition());
  std::unique_ptr<ceres::CostFunction> cost(ImuPreintegrationFactor::Create(pre, g));
  ins::ImuBias shifted = lin;
  shifted << 1.3e-3, -4e-4, 1e-4, 0.06, 0.0, -0.02;
  for (const ins::ImuBias& b : {lin, shifted}) {
    const auto r = test::evaluateResiduals(*cost, consistentStates(*pre, b, g).blocks());
    // Whitened residuals: 1e-6 sigma is far below any effect (the sigmas are ~1e-4 rad, mm, mm/s).
    for (double x : r) EXPECT_NEAR(x, 0.0, 1e-6);
  }
  // A 1 cm position offset at j shows up in the position residuals only.
  States s = consistentStates(*pre, lin, g);
  s.p_j.x() += 0.01;
  const auto r = test::evaluateResiduals(*cost, s.blocks());
  double rotationAndVelocity = 0, position = 0;
  for (int k = 0; k < 6; ++k) rotationAndVelocity += std::abs(r[k]);
  for (int k = 6; k < 9; ++k) position += std::abs(r[k]);
  EXPECT_LT(rotationAndVelocity, 1e-6);  // S is lower triangular: position comes last
  EXPECT_GT(position, 1.0);
}

TEST(ImuPreintegrationFactor, WhitenedCovarianceIsIdentity) {
  const auto pre = turningSecond(ins::ImuBias::Zero());
  const ImuPreintegrationFactor f(pre, normalGravityEcef(test::roverPosition()));
  const Eigen::Matrix<double, 9, 9> w = f.sqrtInformation() * pre->covariance() * f.sqrtInformation().transpose();
  EXPECT_LT((w - Eigen::Matrix<double, 9, 9>::Identity()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(ImuPreintegrationFactor, JacobiansMatchNumericDifferences) {
  const auto pre = turningSecond(ins::ImuBias::Zero());
  const Eigen::Vector3d g = normalGravityEcef(test::roverPosition());
  std::unique_ptr<ceres::CostFunction> cost(ImuPreintegrationFactor::Create(pre, g));
  ins::ImuBias b;
  b << 2e-3, -1e-3, 5e-4, 0.1, -0.05, 0.08;
  States s = consistentStates(*pre, b, g);
  // Away from the solution, so that no residual is zero.
  s.p_j += Eigen::Vector3d(0.3, -0.2, 0.1);
  s.v_j += Eigen::Vector3d(-0.05, 0.02, 0.04);
  s.q_j = s.q_j * quaternionExp(Eigen::Vector3d(0.02, -0.01, 0.03));
  // Relative step 1e-6 of a 6.4e6 m position is 6 m: still linear for these residuals (the
  // factor is linear in positions), and the quaternion entries step by 1e-6.
  EXPECT_TRUE(test::jacobiansMatchNumeric(*cost, s.blocks(), 1e-5));
}

TEST(ImuPreintegrationFactor, RefusesAnEmptyIntervalAndBadGravity) {
  const auto empty = std::make_shared<ins::ImuPreintegration>();
  EXPECT_THROW(ImuPreintegrationFactor(empty, Eigen::Vector3d(0, 0, -9.8)), Error);
  const auto pre = turningSecond(ins::ImuBias::Zero());
  EXPECT_THROW(ImuPreintegrationFactor(pre, Eigen::Vector3d(0, std::nan(""), -9.8)), Error);
  EXPECT_THROW(ImuPreintegrationFactor(nullptr, Eigen::Vector3d(0, 0, -9.8)), Error);
}

}  // namespace
}  // namespace slipguard::factors
