// ImuPreintegration: predictions from exact (noise-free) samples against the strapdown of
// ins/strapdown.h and the exact trajectory, over 1 s and 9 s (a GNSS gap); the Earth-rate terms
// (a point at rest on the rotating Earth); first-order bias Jacobians against re-integration;
// the propagated covariance against a Monte Carlo of white noise; bad input.
#include "exact_trajectory.h"
#include "slipguard/core/constants.h"
#include "slipguard/core/earth.h"
#include "slipguard/core/error.h"
#include "slipguard/core/rotations.h"
#include "slipguard/ins/preintegration.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace slipguard::test {
namespace {

const GpsTime kT0 = GpsTime::fromCalendar(2024, 6, 24, 8, 0, 0.0);

ins::PreintegrationNoise someNoise() {
  ins::PreintegrationNoise n;
  n.gyroWhite = Eigen::Vector3d::Constant(1.5e-4);  // about an MPU6050 cluster
  n.accelWhite = Eigen::Vector3d::Constant(1.5e-3);
  return n;
}

CircleScenario manoeuvre() {
  CircleScenario sc;
  sc.origin = {35.0 * constants::kDegToRad, 137.0 * constants::kDegToRad, 50.0};
  sc.r = 60.0;
  sc.W = 2.0 * M_PI / 40.0;  // 9.4 m/s on a 60 m circle, 1.5 m/s^2 centripetal
  sc.A = 0.05;
  sc.w2 = 2.0 * M_PI * 1.5;  // 3 deg roll vibration at 1.5 Hz
  return sc;
}

std::vector<ins::InertialSample> samplesOf(const CircleScenario& sc, double duration, double rateHz) {
  std::vector<ins::InertialSample> s;
  for (int k = 0; k <= static_cast<int>(std::lround(duration * rateHz)); ++k) s.push_back(sc.imu(kT0, k / rateHz));
  return s;
}

struct Errors {
  double position = 0, velocity = 0, attitudeRad = 0;
};

Errors errorsOf(const ins::PredictedState& p, const ins::NavState& truth) {
  return {(p.p - truth.p_e).norm(), (p.v - truth.v_e).norm(), quaternionLog(p.q.conjugate() * truth.q_eb).norm()};
}

// Predicts state(t1) from state(t0) of the exact scenario, gravity at the midpoint.
ins::PredictedState predictExact(const CircleScenario& sc, const std::vector<ins::InertialSample>& samples, double t0,
                                 double t1) {
  const ins::ImuPreintegration pre =
      ins::preintegrate(samples, kT0 + t0, kT0 + t1, ins::ImuBias::Zero(), someNoise());
  const ins::NavState a = sc.state(kT0, t0), b = sc.state(kT0, t1);
  return pre.predict(a.p_e, a.v_e, a.q_eb, normalGravityEcef(0.5 * (a.p_e + b.p_e)), ins::ImuBias::Zero());
}

TEST(Preintegration, MatchesStrapdownAndTruthOverOneSecondAndANineSecondGap) {
  const CircleScenario sc = manoeuvre();
  const auto samples = samplesOf(sc, 30.0, 100.0);
  for (const double T : {1.0, 9.0}) {
    const double t0 = 10.3;  // on sample 1030; the next test puts the ends between samples
    const ins::PredictedState p = predictExact(sc, samples, t0, t0 + T);
    ins::Strapdown sd(sc.state(kT0, t0));
    for (int k = 1030; k < 1030 + static_cast<int>(T * 100); ++k) sd.stepSamples(samples[k], samples[k + 1]);
    const ins::NavState truth = sc.state(kT0, t0 + T);
    const Errors vsStrapdown = errorsOf(p, sd.state()), vsTruth = errorsOf(p, truth);
    const Errors strapdownVsTruth = errorsOf({sd.state().p_e, sd.state().v_e, sd.state().q_eb}, truth);
    SCOPED_TRACE(testing::Message() << "T = " << T << " s: vs strapdown " << vsStrapdown.position << " m "
                                    << vsStrapdown.velocity << " m/s " << vsStrapdown.attitudeRad << " rad; vs truth "
                                    << vsTruth.position << " m; strapdown vs truth " << strapdownVsTruth.position << " m");
    // The two integrations of the same samples agree far inside the strapdown's own error
    // against truth (its 100 Hz truncation error), and at the 1e-6 level of the strapdown tests.
    // Over 9 s the constant gravity (at the chord's midpoint, 20 m off the arc) and the first-order
    // Earth-rate terms leave 1 mm, a fifth of the strapdown's own 100 Hz truncation error.
    // Measured: 1 s: 7.9e-7 m, 2.1e-7 m/s, 1e-15 rad; 9 s: 9.9e-4 m, 1.3e-4 m/s, 6e-15 rad.
    EXPECT_LT(vsStrapdown.position, T < 2 ? 1.2e-6 : 1.5e-3);
    EXPECT_LT(vsStrapdown.velocity, T < 2 ? 4e-7 : 2e-4);
    EXPECT_LT(vsStrapdown.attitudeRad, 1e-12);
    EXPECT_LT(vsTruth.position, 1.5 * strapdownVsTruth.position);
  }
}

TEST(Preintegration, IntervalEndsBetweenSamplesAreInterpolated) {
  // A GNSS epoch 4 ms after an IMU sample: the prediction from 10.304 s to 11.304 s.
  const CircleScenario sc = manoeuvre();
  const auto samples = samplesOf(sc, 20.0, 100.0);
  // The scheme's own 100 Hz truncation error under the 1.5 Hz vibration is the yardstick: the
  // same interval on sample instants.
  const Errors between = errorsOf(predictExact(sc, samples, 10.304, 11.304), sc.state(kT0, 11.304));
  const Errors on = errorsOf(predictExact(sc, samples, 10.30, 11.30), sc.state(kT0, 11.30));
  SCOPED_TRACE(testing::Message() << "between samples " << between.position << " m " << between.velocity << " m/s "
                                  << between.attitudeRad << " rad; on samples " << on.position << " m " << on.velocity
                                  << " m/s " << on.attitudeRad << " rad");
  EXPECT_LT(between.position, 1.5 * on.position + 1e-6);
  EXPECT_LT(between.velocity, 1.5 * on.velocity + 1e-6);
  EXPECT_LT(between.attitudeRad, 1.5 * on.attitudeRad + 1e-8);
}

TEST(Preintegration, PointAtRestOnTheRotatingEarthStaysPutOverTenSeconds) {
  // f = -C_be g and w_ib = C_be w_ie: only the Earth-rate terms keep the point in place. Without
  // them the position would be off by w_ie g T^3 / 3 ~ 0.24 m after 10 s.
  CircleScenario sc = manoeuvre();
  sc.r = 0.0;
  sc.W = 0.0;
  sc.A = 0.0;
  const auto samples = samplesOf(sc, 10.0, 100.0);
  const Errors e = errorsOf(predictExact(sc, samples, 0.0, 10.0), sc.state(kT0, 10.0));
  EXPECT_LT(e.position, 1e-4);  // w_ie^2 g T^4 / 24 = 2e-5 m is the neglected term
  EXPECT_LT(e.velocity, 3e-5);  // measured 2.1e-5 m/s (w_ie^2 g T^3 / 6 = 8.7e-6 m/s neglected, and round-off)
  EXPECT_LT(e.attitudeRad, 1e-9);
}

TEST(Preintegration, BiasJacobiansPredictReintegration) {
  const CircleScenario sc = manoeuvre();
  const auto samples = samplesOf(sc, 12.0, 100.0);
  ins::ImuBias b0, db;
  b0 << 1e-3, -2e-3, 5e-4, 0.05, -0.03, 0.02;
  db << 2e-4, -1e-4, 3e-4, 0.01, 0.02, -0.015;
  const ins::ImuPreintegration lin = ins::preintegrate(samples, kT0 + 2.0, kT0 + 3.0, b0, someNoise());
  const ins::ImuPreintegration re = ins::preintegrate(samples, kT0 + 2.0, kT0 + 3.0, b0 + db, someNoise());
  const Eigen::Vector3d dbg = db.head<3>(), dba = db.tail<3>();
  const Eigen::Quaterniond dR = lin.deltaRotation() * quaternionExp(lin.dR_dbg() * dbg);
  const Eigen::Vector3d dV = lin.deltaVelocity() + lin.dV_dbg() * dbg + lin.dV_dba() * dba;
  const Eigen::Vector3d dP = lin.deltaPosition() + lin.dP_dbg() * dbg + lin.dP_dba() * dba;
  // First order: the remaining error is second order in the bias change, against the change
  // itself (1e-2 m/s, 1e-2 m, 3e-4 rad here).
  const double changeV = (re.deltaVelocity() - lin.deltaVelocity()).norm();
  EXPECT_GT(changeV, 1e-2);
  EXPECT_LT((dV - re.deltaVelocity()).norm(), 1e-3 * changeV);
  EXPECT_LT((dP - re.deltaPosition()).norm(), 1e-3 * (re.deltaPosition() - lin.deltaPosition()).norm());
  EXPECT_LT(quaternionLog(dR.conjugate() * re.deltaRotation()).norm(),
            1e-3 * quaternionLog(lin.deltaRotation().conjugate() * re.deltaRotation()).norm());
}

TEST(Preintegration, CovarianceMatchesMonteCarloOfWhiteNoise) {
  const CircleScenario sc = manoeuvre();
  const double rate = 100.0, T = 2.0;
  const auto exact = samplesOf(sc, T, rate);
  const ins::PreintegrationNoise noise = someNoise();
  const ins::ImuPreintegration nominal = ins::preintegrate(exact, kT0, kT0 + T, ins::ImuBias::Zero(), noise);
  // Per-sample sigma N / sqrt(dt): the samples are interval averages of white noise.
  std::mt19937 rng(7);
  std::normal_distribution<double> unit;
  const double sg = noise.gyroWhite.x() * std::sqrt(rate), sa = noise.accelWhite.x() * std::sqrt(rate);
  const int runs = 400;
  Eigen::Matrix<double, 9, 9> sum = Eigen::Matrix<double, 9, 9>::Zero();
  for (int run = 0; run < runs; ++run) {
    // Piecewise-constant noise: each interval's rate is held, so both of its end samples carry
    // the same noise draw (the scheme's linear interpolation then sees a constant).
    ins::ImuPreintegration p(ins::ImuBias::Zero(), noise);
    for (std::size_t k = 0; k + 1 < exact.size(); ++k) {
      const Eigen::Vector3d ng(unit(rng) * sg, unit(rng) * sg, unit(rng) * sg);
      const Eigen::Vector3d na(unit(rng) * sa, unit(rng) * sa, unit(rng) * sa);
      ins::InertialSample a = exact[k], b = exact[k + 1];
      a.omega_ib_b += ng, b.omega_ib_b += ng, a.f_b += na, b.f_b += na;
      p.integrate(a, b);
    }
    Eigen::Matrix<double, 9, 1> e;
    e << quaternionLog(nominal.deltaRotation().conjugate() * p.deltaRotation()),
        p.deltaVelocity() - nominal.deltaVelocity(), p.deltaPosition() - nominal.deltaPosition();
    sum += e * e.transpose();
  }
  const Eigen::Matrix<double, 9, 9> sample = sum / runs;
  for (int i = 0; i < 9; ++i) {
    const double ratio = sample(i, i) / nominal.covariance()(i, i);
    EXPECT_NEAR(ratio, 1.0, 0.2) << "diagonal " << i;  // 400 runs: the variance estimate is good to ~7 % (1 sigma)
  }
}

TEST(Preintegration, RefusesUncoveredIntervalsAndOutOfOrderSamples) {
  const CircleScenario sc = manoeuvre();
  const auto samples = samplesOf(sc, 5.0, 100.0);
  EXPECT_THROW(ins::preintegrate(samples, kT0 + 4.5, kT0 + 5.5, ins::ImuBias::Zero(), someNoise()), Error);
  EXPECT_THROW(ins::preintegrate(samples, kT0 - 0.5, kT0 + 1.0, ins::ImuBias::Zero(), someNoise()), Error);
  EXPECT_THROW(ins::preintegrate(samples, kT0 + 2.0, kT0 + 2.0, ins::ImuBias::Zero(), someNoise()), Error);
  ins::ImuPreintegration p(ins::ImuBias::Zero(), someNoise());
  EXPECT_THROW(p.integrate(samples[3], samples[2]), Error);
  // Exactly the record's span works.
  EXPECT_NO_THROW(ins::preintegrate(samples, kT0, kT0 + 5.0, ins::ImuBias::Zero(), someNoise()));
}

}  // namespace
}  // namespace slipguard::test
