// Lever-arm GNSS factors: the antenna position and velocity of a rotated, turning body by hand;
// each adapter equals its GNSS-only factor evaluated at the antenna; Jacobians of every block
// against numeric differences; the analytic adapters equal automatic differentiation of their
// templates.
#include "factors/antenna_lever_arm.h"

#include "jacobian_check.h"
#include "slipguard/core/constants.h"
#include "slipguard/core/rotations.h"
#include "synthetic_geometry.h"

#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <memory>
#include <random>

namespace slipguard::factors {
namespace {

// Through a 2e7 m range, a quaternion step h moves the residual by 0.3 h m against a rounding of
// 4e-9 m: the numeric derivative is good to ~3e-5 absolute at h = 1e-4 (640 m in position, whose
// truncation (h / range)^2 ~ 1e-9 is harmless). The lever-arm terms alone are checked exactly
// in LeverArmTermsHaveExactJacobians.
constexpr double kStep = 1e-4;
constexpr double kTolerance = 1e-3;  // of the smallest entries (0.05 of the largest): 2.6e-5 absolute

// The antenna position and velocity as a cost function of (p, v, q), for their Jacobians.
struct AntennaTerms {
  Eigen::Vector3d lever, rate;
  template <typename T>
  bool operator()(const T* p, const T* v, const T* q, T* out) const {
    antennaPosition(p, q, lever, out);
    antennaVelocity(v, q, lever, rate, out + 3);
    return true;
  }
};

std::vector<double> block(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }
std::vector<double> block(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

TEST(AntennaLeverArm, PositionAndVelocityByHand) {
  // Body z up along ECEF x after a +90 deg turn about ECEF y: C l = (0.1, 0, 0) for l = (0, 0, 0.1).
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  const double p[3] = {1.0, 2.0, 3.0}, v[3] = {0.5, 0.0, 0.0};
  const double qq[4] = {q.x(), q.y(), q.z(), q.w()};
  const Eigen::Vector3d lever(0.0, 0.0, 0.1), rate(0.0, 1.0, 0.0);  // 1 rad/s about body y
  double a[3], av[3];
  antennaPosition(p, qq, lever, a);
  EXPECT_NEAR(a[0], 1.1, 1e-12);
  EXPECT_NEAR(a[1], 2.0, 1e-12);
  EXPECT_NEAR(a[2], 3.0, 1e-12);
  // w x l = (0.1, 0, 0) in the body, C of it = (0, 0, -0.1); the Earth term -w_ie x (0.1, 0, 0).
  antennaVelocity(v, qq, lever, rate, av);
  EXPECT_NEAR(av[0], 0.5, 1e-12);
  EXPECT_NEAR(av[1], -constants::kEarthRotationRate * 0.1, 1e-15);
  EXPECT_NEAR(av[2], -0.1, 1e-12);
}

TEST(AntennaLeverArm, LeverArmTermsHaveExactJacobians) {
  ceres::AutoDiffCostFunction<AntennaTerms, 6, 3, 3, 4> cost(
      new AntennaTerms{Eigen::Vector3d(0.02, -0.01, 0.3), Eigen::Vector3d(0.1, -0.05, 0.4)});
  const Eigen::Quaterniond q = quaternionExp(Eigen::Vector3d(0.2, -0.5, 1.2));
  EXPECT_TRUE(test::jacobiansMatchNumeric(cost, {{1.0, -2.0, 0.5}, {6.0, -3.0, 0.2}, block(q)}, 1e-7));
}

// The antenna position's Jacobian in the manifold's tangent, against central differences of
// p + C(Plus(q, delta)) l; and the size of the attitude term: a rotation by 2 |delta|, so a
// small delta about body z moves a 1 m arm along x by 2 |delta| sideways.
TEST(AntennaLeverArm, TangentJacobianMatchesTheManifoldsPlus) {
  const Eigen::Quaterniond q = quaternionExp(Eigen::Vector3d(0.4, -0.9, 2.1));
  const double qq[4] = {q.x(), q.y(), q.z(), q.w()}, p[3] = {1.0, 2.0, 3.0};
  const Eigen::Vector3d lever(0.3, -0.2, 0.9);
  const Eigen::Matrix<double, 3, 6> J = antennaPositionTangentJacobian(qq, lever);
  const ceres::EigenQuaternionManifold manifold;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    double delta[3] = {0, 0, 0}, plus[4], minus[4], a[3], b[3];
    delta[k] = h;
    manifold.Plus(qq, delta, plus);
    delta[k] = -h;
    manifold.Plus(qq, delta, minus);
    antennaPosition(p, plus, lever, a);
    antennaPosition(p, minus, lever, b);
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(J(r, 3 + k), (a[r] - b[r]) / (2 * h), 1e-8) << r << " " << k;
  }
  EXPECT_TRUE(J.leftCols<3>().isIdentity());
  const double identity[4] = {0, 0, 0, 1};
  const Eigen::Matrix<double, 3, 6> J0 = antennaPositionTangentJacobian(identity, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(J0(1, 5), 2.0, 1e-12);  // d y / d delta_z
}

TEST(AntennaLeverArm, AdaptersEqualTheirGnssFactorsAtTheAntennaAndHaveRightJacobians) {
  const Eigen::Vector3d imu = test::roverPosition(), vel(6.0, -3.0, 0.2);
  const Eigen::Quaterniond q = quaternionExp(Eigen::Vector3d(0.2, -0.5, 1.2));
  const Eigen::Vector3d lever(0.02, -0.01, 0.3), rate(0.1, -0.05, 0.4);
  DdSatellites sats;
  sats.sat = test::satelliteAt(imu, 40.0, 50.0);
  sats.ref = test::satelliteAt(imu, 200.0, 75.0);
  sats.satVelocity = test::satelliteVelocity(sats.sat);
  sats.refVelocity = test::satelliteVelocity(sats.ref);
  double qq[4] = {q.x(), q.y(), q.z(), q.w()}, ant[3], antVel[3];
  antennaPosition(imu.data(), qq, lever, ant);
  antennaVelocity(vel.data(), qq, lever, rate, antVel);
  const test::Blocks antennaBlocks = {{ant[0], ant[1], ant[2]}, {antVel[0], antVel[1], antVel[2]}};

  const DoubleDifferencedPseudorangeFactor code(sats, 12.3, 4.0, 0.4);
  std::unique_ptr<ceres::CostFunction> plainCode(DoubleDifferencedPseudorangeFactor::Create(sats, 12.3, 4.0, 0.4));
  std::unique_ptr<ceres::CostFunction> armCode(LeverArmPseudorangeFactor::Create(code, lever));
  EXPECT_NEAR(test::evaluateResiduals(*armCode, {block(imu), block(q)})[0],
              test::evaluateResiduals(*plainCode, {antennaBlocks[0]})[0], 1e-9);
  EXPECT_TRUE(test::jacobiansMatchNumeric(*armCode, {block(imu), block(q)}, kTolerance, kStep));

  const double lambda = 0.19;
  const DoubleDifferencedCarrierFactor carrier(sats, 10.0, 4.0, lambda, 0.004);
  std::unique_ptr<ceres::CostFunction> plainCarrier(DoubleDifferencedCarrierFactor::Create(sats, 10.0, 4.0, lambda, 0.004));
  std::unique_ptr<ceres::CostFunction> armCarrier(LeverArmCarrierFactor::Create(carrier, lever));
  EXPECT_NEAR(test::evaluateResiduals(*armCarrier, {block(imu), block(q), {12.0}, {-3.0}})[0],
              test::evaluateResiduals(*plainCarrier, {antennaBlocks[0], {12.0}, {-3.0}})[0], 1e-6);
  EXPECT_TRUE(test::jacobiansMatchNumeric(*armCarrier, {block(imu), block(q), {12.0}, {-3.0}}, kTolerance, kStep));

  const DoubleDifferencedDopplerFactor doppler(sats, 0.7, 0.1, 0.05);
  std::unique_ptr<ceres::CostFunction> plainDoppler(DoubleDifferencedDopplerFactor::Create(sats, 0.7, 0.1, 0.05));
  std::unique_ptr<ceres::CostFunction> armDoppler(LeverArmDopplerFactor::Create(doppler, lever, rate));
  EXPECT_NEAR(test::evaluateResiduals(*armDoppler, {block(imu), block(vel), block(q)})[0],
              test::evaluateResiduals(*plainDoppler, antennaBlocks)[0], 1e-9);
  EXPECT_TRUE(test::jacobiansMatchNumeric(*armDoppler, {block(imu), block(vel), block(q)}, kTolerance, kStep));
}

TEST(AntennaLeverArm, AnalyticAdaptersEqualAutomaticDifferentiation) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> offset(-50.0, 50.0), speed(-20.0, 20.0), axis(-2.0, 2.0),
      angle(0.0, 360.0), elevation(10.0, 85.0), arm(-0.5, 0.5);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector3d imu = test::roverPosition() + Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    const Eigen::Vector3d vel(speed(rng), speed(rng), speed(rng)), lever(arm(rng), arm(rng), arm(rng));
    const Eigen::Vector3d rate(0.3 * axis(rng), 0.3 * axis(rng), 0.3 * axis(rng));
    const Eigen::Quaterniond q = quaternionExp(Eigen::Vector3d(axis(rng), axis(rng), axis(rng)));
    DdSatellites sats;
    sats.sat = test::satelliteAt(imu, angle(rng), elevation(rng));
    sats.ref = test::satelliteAt(imu, angle(rng), elevation(rng));
    sats.satVelocity = test::satelliteVelocity(sats.sat);
    sats.refVelocity = test::satelliteVelocity(sats.ref);

    const LeverArmPseudorangeFactor code(DoubleDifferencedPseudorangeFactor(sats, 12.3, 4.0, 0.4), lever);
    std::unique_ptr<ceres::CostFunction> analyticCode(LeverArmPseudorangeFactor::Create(
        DoubleDifferencedPseudorangeFactor(sats, 12.3, 4.0, 0.4), lever));
    const ceres::AutoDiffCostFunction<LeverArmPseudorangeFactor, 1, 3, 4> referenceCode(new LeverArmPseudorangeFactor(code));
    EXPECT_TRUE(test::sameResidualsAndJacobians(*analyticCode, referenceCode, {block(imu), block(q)}, 3e-8))
        << "trial " << trial;

    const DoubleDifferencedCarrierFactor innerCarrier(sats, 10.0, 4.0, 0.19, 0.004);
    std::unique_ptr<ceres::CostFunction> analyticCarrier(LeverArmCarrierFactor::Create(innerCarrier, lever));
    const ceres::AutoDiffCostFunction<LeverArmCarrierFactor, 1, 3, 4, 1, 1> referenceCarrier(
        new LeverArmCarrierFactor(innerCarrier, lever));
    EXPECT_TRUE(test::sameResidualsAndJacobians(*analyticCarrier, referenceCarrier,
                                                {block(imu), block(q), {12.0}, {-3.0}}, 3e-6))
        << "trial " << trial;

    const DoubleDifferencedDopplerFactor innerDoppler(sats, 0.7, 0.1, 0.05);
    std::unique_ptr<ceres::CostFunction> analyticDoppler(LeverArmDopplerFactor::Create(innerDoppler, lever, rate));
    const ceres::AutoDiffCostFunction<LeverArmDopplerFactor, 1, 3, 3, 4> referenceDoppler(
        new LeverArmDopplerFactor(innerDoppler, lever, rate));
    EXPECT_TRUE(test::sameResidualsAndJacobians(*analyticDoppler, referenceDoppler, {block(imu), block(vel), block(q)},
                                                1e-9))
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace slipguard::factors
