// The IMU side of `slipguard solve` per GNSS epoch (Google Benchmark), issue 9's "preintegration
// cost per GNSS epoch with 4 IMUs at 100 Hz":
//   1. fusion: 4 IMUs at 100 Hz -> the virtual IMU (imu/ ClusterFusion, fault detection on), on
//      synthetic board samples (IMU i offset by i * 0.4 ms, as imu_bench) of 1, 10 and 60 s: the
//      cost per second of data = per GNSS epoch at 1 Hz (counter s_per_gnss_epoch, from CPU time);
//      and without fault detection (the consistency test's share);
//   2. preintegration of one GNSS interval (1 s = 100 fused samples) on a circle drive
//      (tests/ins/exact_trajectory.h), with the epochs on samples and between them (interpolated
//      ends), from the session's whole sample vector as the solve calls it;
//   3. what a solver iteration costs per epoch: the preintegrated IMU factor's and the GNSS
//      factors' Evaluate with Jacobians (autodiff), lever-arm adapters vs the GNSS-only factors;
//   4. on ../shared/data/sim_drive_a (when present): the IMU part of the solve's read_s, i.e.
//      reading imu.csv, fusing it (4 IMUs, and IMU 0 alone) and the whole graph::readImuSession
//      (read + fusion + the Allan noise model of its static stretches).
// Run: preintegration_bench [--benchmark_filter=...] (SLIPGUARD_SHARED_DATA overrides the data folder)
#include "ins/exact_trajectory.h"

#include "factors/antenna_lever_arm.h"
#include "factors/dd_carrier_factor.h"
#include "factors/dd_doppler_factor.h"
#include "factors/dd_pseudorange_factor.h"
#include "factors/imu_preintegration_factor.h"
#include "slipguard/core/earth.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/imu/cluster_description.h"
#include "slipguard/imu/cluster_fusion.h"
#include "slipguard/imu/imu_log.h"
#include "slipguard/imu/synthetic_noise.h"
#include "slipguard/ins/preintegration.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace slipguard;
namespace fs = std::filesystem;

const GpsTime kT0 = GpsTime::fromCalendar(2024, 6, 24, 8, 0, 0.0);
constexpr double kRate = 100.0;

// ---------------------------------------------------------------------------------------------
// 1. Fusion of 4 IMUs at 100 Hz

struct SyntheticCluster {
  imu::ClusterDescription cluster;
  std::map<int, std::vector<imu::BoardSample>> samples;
};

SyntheticCluster syntheticCluster(double seconds) {
  SyntheticCluster c;
  const std::size_t n = static_cast<std::size_t>(seconds * kRate);
  const double dt = 1.0 / kRate;
  std::mt19937_64 rng(42);
  const double pos[4][2] = {{0.005, 0.005}, {-0.005, 0.005}, {-0.005, -0.005}, {0.005, -0.005}};
  for (int i = 0; i < 4; ++i) {
    imu::ImuDescription d;
    d.id = i;
    d.positionM = {pos[i][0], pos[i][1], 0};
    d.calibration = imu::ImuCalibration{};
    c.cluster.imus.push_back(d);
    std::vector<std::vector<double>> ch;
    for (int a = 0; a < 6; ++a) ch.push_back(imu::whiteNoise(n, dt, a < 3 ? 5.8e-5 : 2.2e-3, rng));
    auto& s = c.samples[i];
    s.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      s[k].time = kT0 + (0.0004 * i + static_cast<double>(k) * dt);
      for (int a = 0; a < 3; ++a) s[k].gyro[a] = ch[a][k], s[k].accel[a] = ch[3 + a][k];
      s[k].accel.z() += 9.8;
      s[k].rawGyro = s[k].gyro;
      s[k].rawAccel = s[k].accel;
    }
  }
  c.cluster.rateHz = kRate;
  return c;
}

void BM_ClusterFusion4Imus(benchmark::State& state) {
  const double seconds = static_cast<double>(state.range(0));
  const SyntheticCluster c = syntheticCluster(seconds);
  WarningLog warnings;
  warnings.setSink(nullptr);
  const imu::ClusterFusion fusion(c.cluster, imu::FusionOptions{});
  std::size_t epochs = 0;
  for (auto _ : state) {
    const imu::FusionResult r = fusion.fuse(c.samples, warnings);
    epochs = r.epochs.size();
    benchmark::DoNotOptimize(r.gyro.data());
  }
  // Per second of data = per GNSS epoch at 1 Hz.
  state.counters["s_per_gnss_epoch"] =
      benchmark::Counter(seconds, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["fused_epochs"] = static_cast<double>(epochs);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(4 * seconds * kRate));  // input samples
}
BENCHMARK(BM_ClusterFusion4Imus)->Arg(1)->Arg(10)->Arg(60)->Unit(benchmark::kMicrosecond);

// The same without fault detection (the consistency test's share of the fusion).
void BM_ClusterFusion4ImusNoFaultDetection(benchmark::State& state) {
  const double seconds = static_cast<double>(state.range(0));
  const SyntheticCluster c = syntheticCluster(seconds);
  WarningLog warnings;
  warnings.setSink(nullptr);
  imu::FusionOptions fo;
  fo.faultDetection = false;
  const imu::ClusterFusion fusion(c.cluster, fo);
  for (auto _ : state) {
    const imu::FusionResult r = fusion.fuse(c.samples, warnings);
    benchmark::DoNotOptimize(r.gyro.data());
  }
  state.counters["s_per_gnss_epoch"] =
      benchmark::Counter(seconds, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ClusterFusion4ImusNoFaultDetection)->Arg(1)->Arg(60)->Unit(benchmark::kMicrosecond);

// ---------------------------------------------------------------------------------------------
// 2. Preintegration of one GNSS interval

// A fused-IMU session of `seconds` at 100 Hz on a circle with roll oscillation.
std::vector<ins::InertialSample> circleSession(double seconds) {
  test::CircleScenario sc;
  sc.origin = {0.6132, 2.3907, 60.0};  // near the nagoya base, rad / m
  sc.A = 0.05;
  sc.w2 = 6.0;
  std::vector<ins::InertialSample> s;
  const int n = static_cast<int>(seconds * kRate) + 1;
  for (int k = 0; k < n; ++k) s.push_back(sc.imu(kT0, k / kRate));
  return s;
}

ins::PreintegrationNoise mpuNoise() {
  ins::PreintegrationNoise n;
  n.gyroWhite.setConstant(2.7e-5);  // ~0.094 deg/sqrt(h): the cluster's measured ARW
  n.accelWhite.setConstant(1.3e-3);
  return n;
}

// state.range(0): offset of the GNSS epoch from the IMU samples in microseconds (0: on a sample).
void BM_PreintegrateOneEpoch(benchmark::State& state) {
  const std::vector<ins::InertialSample> samples = circleSession(60.0);
  const double offset = static_cast<double>(state.range(0)) * 1e-6;
  ins::ImuBias bias = ins::ImuBias::Zero();
  bias << 1e-4, -2e-4, 5e-5, 0.01, -0.02, 0.005;
  const ins::PreintegrationNoise noise = mpuNoise();
  int k = 0;
  for (auto _ : state) {
    const GpsTime t0 = kT0 + (1.0 + (k % 50) + offset);
    const ins::ImuPreintegration p = ins::preintegrate(samples, t0, t0 + 1.0, bias, noise);
    benchmark::DoNotOptimize(p.covariance().data());
    ++k;
  }
  state.counters["s_per_gnss_epoch"] =
      benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(state.iterations() * 100);  // 100 sample intervals per epoch
}
BENCHMARK(BM_PreintegrateOneEpoch)->Arg(0)->Arg(3000)->Unit(benchmark::kMicrosecond);

// One sample interval: ImuPreintegration::integrate (Bortz step, moments, bias Jacobians, 9x9 covariance).
void BM_PreintegrationIntegrateStep(benchmark::State& state) {
  const std::vector<ins::InertialSample> samples = circleSession(10.0);
  ins::ImuPreintegration p(ins::ImuBias::Zero(), mpuNoise());
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ % (samples.size() - 1);
    if (i == 0) p = ins::ImuPreintegration(ins::ImuBias::Zero(), mpuNoise());
    p.integrate(samples[i], samples[i + 1]);
    benchmark::DoNotOptimize(p.covariance().data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PreintegrationIntegrateStep)->Unit(benchmark::kNanosecond);

// ---------------------------------------------------------------------------------------------
// 3. Factor evaluation with Jacobians (one solver iteration evaluates each once)

struct FactorFixture {
  Eigen::Vector3d p, v;
  Eigen::Vector4d q;  // x y z w
  ins::ImuBias bias = ins::ImuBias::Zero();
  Eigen::Vector3d pj, vj;
  Eigen::Vector4d qj;
  double nSat = 1234.0, nRef = -567.0;
  factors::DdSatellites sats;
  FactorFixture() {
    test::CircleScenario sc;
    sc.origin = {0.6132, 2.3907, 60.0};
    const auto a = sc.at(1.0), b = sc.at(2.0);
    p = a.p, v = a.v, pj = b.p, vj = b.v;
    q = Eigen::Quaterniond(a.C_eb).coeffs();
    qj = Eigen::Quaterniond(b.C_eb).coeffs();
    const Eigen::Vector3d up = p.normalized();
    sats.sat = p + 2.0e7 * (up + Eigen::Vector3d(0.3, 0.1, 0.0)).normalized();
    sats.ref = p + 2.1e7 * (up + Eigen::Vector3d(-0.2, 0.4, 0.1)).normalized();
    sats.satVelocity = {1200.0, -2500.0, 800.0};
    sats.refVelocity = {-900.0, 1500.0, 2600.0};
  }
};

void evaluateLoop(benchmark::State& state, ceres::CostFunction& f, std::vector<double*> blocks) {
  const int nRes = f.num_residuals();
  std::vector<double> residuals(static_cast<std::size_t>(nRes));
  std::vector<std::vector<double>> jac;
  std::vector<double*> jacPtr;
  for (const int size : f.parameter_block_sizes()) jac.emplace_back(static_cast<std::size_t>(nRes * size));
  for (auto& j : jac) jacPtr.push_back(j.data());
  for (auto _ : state) {
    f.Evaluate(blocks.data(), residuals.data(), jacPtr.data());
    benchmark::DoNotOptimize(residuals.data());
    benchmark::DoNotOptimize(jacPtr.back());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_EvalCarrierGnssOnly(benchmark::State& state) {
  FactorFixture x;
  std::unique_ptr<ceres::CostFunction> f(factors::DoubleDifferencedCarrierFactor::Create(x.sats, 2.1e5, 1.0e3, 0.19, 0.004));
  evaluateLoop(state, *f, {x.p.data(), &x.nSat, &x.nRef});
}
BENCHMARK(BM_EvalCarrierGnssOnly);

void BM_EvalCarrierLeverArm(benchmark::State& state) {
  FactorFixture x;
  const factors::DoubleDifferencedCarrierFactor inner(x.sats, 2.1e5, 1.0e3, 0.19, 0.004);
  std::unique_ptr<ceres::CostFunction> f(factors::LeverArmCarrierFactor::Create(inner, Eigen::Vector3d(0, 0, 0.1)));
  evaluateLoop(state, *f, {x.p.data(), x.q.data(), &x.nSat, &x.nRef});
}
BENCHMARK(BM_EvalCarrierLeverArm);

void BM_EvalCodeGnssOnly(benchmark::State& state) {
  FactorFixture x;
  std::unique_ptr<ceres::CostFunction> f(factors::DoubleDifferencedPseudorangeFactor::Create(x.sats, 2.1e5, 1.0e3, 0.4));
  evaluateLoop(state, *f, {x.p.data()});
}
BENCHMARK(BM_EvalCodeGnssOnly);

void BM_EvalCodeLeverArm(benchmark::State& state) {
  FactorFixture x;
  const factors::DoubleDifferencedPseudorangeFactor inner(x.sats, 2.1e5, 1.0e3, 0.4);
  std::unique_ptr<ceres::CostFunction> f(factors::LeverArmPseudorangeFactor::Create(inner, Eigen::Vector3d(0, 0, 0.1)));
  evaluateLoop(state, *f, {x.p.data(), x.q.data()});
}
BENCHMARK(BM_EvalCodeLeverArm);

void BM_EvalDopplerGnssOnly(benchmark::State& state) {
  FactorFixture x;
  std::unique_ptr<ceres::CostFunction> f(factors::DoubleDifferencedDopplerFactor::Create(x.sats, 150.0, 10.0, 0.07));
  evaluateLoop(state, *f, {x.p.data(), x.v.data()});
}
BENCHMARK(BM_EvalDopplerGnssOnly);

void BM_EvalDopplerLeverArm(benchmark::State& state) {
  FactorFixture x;
  const factors::DoubleDifferencedDopplerFactor inner(x.sats, 150.0, 10.0, 0.07);
  std::unique_ptr<ceres::CostFunction> f(
      factors::LeverArmDopplerFactor::Create(inner, Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0.01, -0.02, 0.2)));
  evaluateLoop(state, *f, {x.p.data(), x.v.data(), x.q.data()});
}
BENCHMARK(BM_EvalDopplerLeverArm);

void BM_EvalImuPreintegrationFactor(benchmark::State& state) {
  FactorFixture x;
  const std::vector<ins::InertialSample> samples = circleSession(3.0);
  auto pre = std::make_shared<ins::ImuPreintegration>(
      ins::preintegrate(samples, kT0 + 1.0, kT0 + 2.0, ins::ImuBias::Zero(), mpuNoise()));
  std::unique_ptr<ceres::CostFunction> f(factors::ImuPreintegrationFactor::Create(pre, normalGravityEcef(x.p)));
  evaluateLoop(state, *f, {x.p.data(), x.q.data(), x.v.data(), x.bias.data(), x.pj.data(), x.qj.data(), x.vj.data()});
}
BENCHMARK(BM_EvalImuPreintegrationFactor);

// ---------------------------------------------------------------------------------------------
// 4. sim_drive_a: the IMU part of the solve's read_s

fs::path simDriveA() {
  std::string data = SLIPGUARD_SHARED_DATA_DIR;
  if (const char* env = std::getenv("SLIPGUARD_SHARED_DATA")) data = env;
  return fs::path(data) / "sim_drive_a";
}

bool haveSimDriveA() { return fs::exists(simDriveA() / "imu.csv") && fs::exists(simDriveA() / "cluster.yaml"); }

const imu::ImuLog& simDriveALog() {
  static const imu::ImuLog log = [] {
    WarningLog w;
    w.setSink(nullptr);
    return imu::readImuLog((simDriveA() / "imu.csv").string(), w);
  }();
  return log;
}

void BM_SimDriveA_ReadImuCsv(benchmark::State& state) {
  if (!haveSimDriveA()) return state.SkipWithError("../shared/data/sim_drive_a not found");
  std::size_t n = 0;
  for (auto _ : state) {
    WarningLog w;
    w.setSink(nullptr);
    const imu::ImuLog log = imu::readImuLog((simDriveA() / "imu.csv").string(), w);
    n = log.samples.size();
    benchmark::DoNotOptimize(log.samples.data());
  }
  state.counters["samples"] = static_cast<double>(n);
}
BENCHMARK(BM_SimDriveA_ReadImuCsv)->Unit(benchmark::kMillisecond)->Iterations(5);

// state.range(0): 4 = the cluster, 1 = IMU 0 alone.
void BM_SimDriveA_FuseLog(benchmark::State& state) {
  if (!haveSimDriveA()) return state.SkipWithError("../shared/data/sim_drive_a not found");
  const imu::ClusterDescription cluster = imu::readClusterDescription((simDriveA() / "cluster.yaml").string());
  imu::FusionOptions fo;
  if (state.range(0) == 1) fo.select = {0};
  const imu::ImuLog& log = simDriveALog();
  double seconds = 0;
  for (auto _ : state) {
    WarningLog w;
    w.setSink(nullptr);
    const imu::FusionResult r = imu::ClusterFusion(cluster, fo).fuseLog(log, w);
    seconds = r.epochs.empty() ? 0 : (r.epochs.back() - r.epochs.front());
    benchmark::DoNotOptimize(r.gyro.data());
  }
  state.counters["data_s"] = seconds;
  state.counters["s_per_gnss_epoch"] =
      benchmark::Counter(seconds, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SimDriveA_FuseLog)->Arg(4)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(5);

// Everything the solve does with the IMU before building the problem (part of summary.json read_s).
void BM_SimDriveA_ReadImuSession(benchmark::State& state) {
  if (!haveSimDriveA()) return state.SkipWithError("../shared/data/sim_drive_a not found");
  io::SolveConfig config;
  config.path = "preintegration_bench";
  config.imu = (simDriveA() / "imu.csv").string();
  config.cluster = (simDriveA() / "cluster.yaml").string();
  if (state.range(0) == 1) config.imuSelect = {0};
  for (auto _ : state) {
    WarningLog w;
    w.setSink(nullptr);
    const graph::ImuSession s = graph::readImuSession(config, w);
    benchmark::DoNotOptimize(s.samples.data());
  }
}
BENCHMARK(BM_SimDriveA_ReadImuSession)->Arg(4)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
