// The IMU-predicted slip test (graph/imu_innovation_screen.h): exactly on a static synthetic
// session with known slips, and measured on sim_drive_a (its slips_truth.csv) after a float
// solve with the 4-IMU cluster and with one MPU6050.
#include "test_support.h"

#include "factors/satellite_range.h"
#include "slipguard/core/constants.h"
#include "slipguard/core/earth.h"
#include "slipguard/core/frames.h"
#include "slipguard/graph/batch_smoother.h"
#include "slipguard/graph/imu_innovation_screen.h"
#include "slipguard/core/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace slipguard::test {
namespace {

using graph::ImuInnovation;
using graph::SlipCandidate;

// ---- A static receiver, five fixed satellites, exact carriers with chosen jumps. ----

struct StaticScene {
  Eigen::Vector3d imuPosition, base;
  Eigen::Vector3d lever{0.0, 0.0, 0.1};
  std::vector<gnss::SatId> sats;
  std::vector<Eigen::Vector3d> satPositions;
  double wavelength = constants::kSpeedOfLight / 1575.42e6;
  std::vector<double> fdmaWavelengths;  // GLONASS-like: one per satellite (empty: all `wavelength`)
  GpsTime t0 = GpsTime::fromWeekSow(2320, 100000.0);
  double lambda(std::size_t i) const { return fdmaWavelengths.empty() ? wavelength : fdmaWavelengths[i]; }
};

// Jumps in cycles by (epoch, satellite index), from that epoch on; LLI where flagged.
struct Jump {
  int epoch, sat;
  double cycles;
  bool lli;
};

// Satellite 5 rises at `risesAt` and is the set's reference from then on (it has no carrier
// at the epoch before: the test falls back to another pivot there).
graph::Session staticSession(const StaticScene& s, const std::vector<Jump>& jumps, int epochs, int risesAt) {
  graph::Session session;
  session.basePosition = s.base;
  session.bands['G'] = {'1'};
  const Eigen::Vector3d antenna = s.imuPosition + s.lever;  // attitude identity
  for (int k = 0; k < epochs; ++k) {
    graph::SessionEpoch e;
    e.time = s.t0 + static_cast<double>(k);
    e.sppValid = e.velocityValid = true;
    e.sppPosition = antenna;
    const double clock = 0.37 * k + 0.05 * k * k;  // the receivers' clock difference drifts (m)
    std::vector<std::size_t> present;              // reference first
    if (k >= risesAt) present.push_back(5);
    for (std::size_t i = 0; i < 5; ++i) present.push_back(i);
    std::vector<double> sdMetres;
    Eigen::VectorXd sdVariance(static_cast<Eigen::Index>(present.size()));
    for (std::size_t m = 0; m < present.size(); ++m) {
      const std::size_t i = present[m];
      graph::SatelliteGeometry g;
      g.roverSat = s.satPositions[i];
      g.baseRange = factors::sagnacRange(g.roverSat, s.base.data());
      g.elevation = azimuthElevation(antenna, g.roverSat).elevation;
      e.geometry[s.sats[i]] = g;
      double cycles = 1000.0 * static_cast<double>(i + 1);  // the SD ambiguity
      bool lli = false;
      for (const auto& j : jumps) {
        if (j.sat != static_cast<int>(i) || k < j.epoch) continue;
        cycles += j.cycles;
        lli = lli || (j.lli && k == j.epoch);
      }
      const double range = factors::sagnacRange(g.roverSat, antenna.data()) - g.baseRange + clock;
      graph::CarrierSingleDifference c;
      c.sat = s.sats[i];
      c.code = c.baseCode = "L1C";
      c.wavelength = s.lambda(i);
      c.phaseCycles = range / c.wavelength + cycles;
      c.codeMetres = range;
      c.lossOfLock = lli;
      e.carriers.push_back(c);
      sdMetres.push_back(c.wavelength * c.phaseCycles);
      sdVariance[static_cast<Eigen::Index>(m)] = 2.0 * gnss::elevationVariance(0.003, 0.003, g.elevation);
    }
    gnss::DoubleDifferenceSet set;
    set.code = set.baseCode = "L1C";
    set.reference = s.sats[present[0]];
    set.fdma = !s.fdmaWavelengths.empty();
    set.wavelength = set.fdma ? 0.0 : s.wavelength;
    set.referenceWavelength = s.lambda(present[0]);
    const Eigen::Index n = static_cast<Eigen::Index>(present.size()) - 1;
    set.values.resize(n), set.metres.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      set.sats.push_back(s.sats[present[static_cast<std::size_t>(i) + 1]]);
      set.wavelengths.push_back(s.lambda(present[static_cast<std::size_t>(i) + 1]));
      set.metres[i] = sdMetres[static_cast<std::size_t>(i) + 1] - sdMetres[0];
      set.values[i] = set.fdma ? set.metres[i] : set.metres[i] / s.wavelength;
    }
    set.covarianceMetres = gnss::doubleDifferenceCovariance(sdVariance);
    set.covariance = set.fdma ? set.covarianceMetres : Eigen::MatrixXd(set.covarianceMetres / (s.wavelength * s.wavelength));
    set.slipFlag.assign(static_cast<std::size_t>(n), false);
    e.sets.push_back(set);
    session.epochs.push_back(e);
  }
  return session;
}

// A board standing still (attitude identity): it turns with the Earth and feels normal gravity.
graph::ImuSession staticImu(const StaticScene& s, double seconds) {
  graph::ImuSession imu;
  imu.leverArm = s.lever;
  imu.noise.gyroWhite = Eigen::Vector3d::Constant(1e-3);
  imu.noise.accelWhite = Eigen::Vector3d::Constant(2e-3);
  imu.gyroRandomWalk = Eigen::Vector3d::Constant(1e-5);
  imu.accelRandomWalk = Eigen::Vector3d::Constant(1e-4);
  for (int i = -1; i <= static_cast<int>(std::lround(seconds * 100.0)) + 1; ++i) {
    ins::InertialSample x;
    x.t = s.t0 + 0.01 * i;
    x.omega_ib_b = earthRotationEcef();
    x.f_b = -normalGravityEcef(s.imuPosition);
    imu.samples.push_back(x);
  }
  return imu;
}

StaticScene staticScene() {
  StaticScene s;
  const Geodetic site{35.0 * constants::kDegToRad, 137.0 * constants::kDegToRad, 50.0};
  s.imuPosition = geodeticToEcef(site);
  s.base = enuToEcef(Eigen::Vector3d(800.0, -300.0, 5.0), s.imuPosition);
  const double enu[6][3] = {{0.1, 0.2, 1.0}, {1.0, 0.3, 0.8}, {-0.8, 0.7, 0.5},
                            {0.2, -1.0, 0.6}, {-0.6, -0.6, 0.4}, {0.05, -0.05, 1.0}};
  for (int i = 0; i < 6; ++i) {
    s.sats.push_back(gnss::SatId{gnss::GnssSystem::Gps, 3 + 4 * i});
    const Eigen::Vector3d dir = Eigen::Vector3d(enu[i][0], enu[i][1], enu[i][2]).normalized();
    s.satPositions.push_back(enuToEcef(2.02e7 * dir, s.imuPosition));
  }
  return s;
}

TEST(ImuInnovationScreen, StaticSceneFindsEachSlipOnItsOwnSatelliteAndTheReferenceSlipOnTheReference) {
  const StaticScene scene = staticScene();
  // +3 cycles on satellite 2 at epoch 4; -2 on the reference at epoch 7; +5 with LLI on
  // satellite 3 at epoch 6 (its arc already breaks there: reported on the new arc). Satellite 5
  // rises at epoch 8 as the new reference: there the pivot is satellite 0 (the highest paired).
  const graph::Session session = staticSession(scene, {{4, 2, 3.0, false}, {7, 0, -2.0, false}, {6, 3, 5.0, true}}, 10, 8);
  const graph::ImuSession imu = staticImu(scene, 9.0);
  graph::SessionProblemOptions options;
  options.imu = &imu;
  graph::SessionProblem problem(session, options);
  for (auto& x : problem.states()) {  // the truth, as a perfect solve would leave it
    Eigen::Map<Eigen::Vector3d>(x.position) = scene.imuPosition;
    Eigen::Map<Eigen::Vector3d>(x.velocity).setZero();
    Eigen::Map<Eigen::Vector4d>(x.attitude) = Eigen::Quaterniond::Identity().coeffs();
    Eigen::Map<ins::ImuBias>(x.bias).setZero();
  }
  const graph::ImuInnovationOptions screen;
  const std::vector<ImuInnovation> all = graph::imuInnovations(problem, screen);
  ASSERT_EQ(all.size(), 9u * 4u + 1u);  // every epoch pair, four DDs (five at epoch 9)
  for (const auto& d : all) {
    EXPECT_EQ(d.pivot, scene.sats[d.epoch == 9 ? 5 : 0]) << "epoch " << d.epoch;
    EXPECT_GT(d.positionVariance, 0.0);
    const bool slipped = d.epoch == 4 || d.epoch == 6 || d.epoch == 7;
    if (!slipped) {
      EXPECT_LT(std::abs(d.innovation), 1e-4) << "epoch " << d.epoch << " " << d.sat.toString();
    }
  }
  const std::vector<SlipCandidate> found = graph::screenImuInnovations(problem, screen);
  ASSERT_EQ(found.size(), 3u);
  std::map<int, SlipCandidate> byEpoch;
  for (const auto& c : found) byEpoch[c.epoch] = c;
  auto expectOn = [&](int epoch, int sat, double cycles, bool newArc) {
    ASSERT_TRUE(byEpoch.count(epoch)) << "epoch " << epoch;
    const SlipCandidate& c = byEpoch[epoch];
    const graph::AmbiguityArc& arc = problem.arcs()[c.arc];
    EXPECT_EQ(arc.sat, scene.sats[static_cast<std::size_t>(sat)]) << "epoch " << epoch;
    EXPECT_EQ(arc.firstEpoch == epoch, newArc) << "epoch " << epoch;
    EXPECT_EQ(c.detector, "imu_innovation");
    EXPECT_NEAR(c.jumpCycles, cycles, 1e-3) << "epoch " << epoch;
    EXPECT_GT(c.statistic, c.threshold);
  };
  expectOn(4, 2, 3.0, false);
  expectOn(6, 3, 5.0, true);
  expectOn(7, 0, -2.0, false);
  // Further apart than maxInterval, no pair is formed.
  graph::ImuInnovationOptions strict;
  strict.maxInterval = 0.5;
  EXPECT_TRUE(graph::imuInnovations(problem, strict).empty());
}

// The same scene with GLONASS-like wavelengths (channels -7..6 apart): each innovation is in
// metres, each candidate's jump in cycles of its own satellite (the reference's for a pivot slip).
TEST(ImuInnovationScreen, FdmaWavelengthsGiveEachJumpInItsOwnSatellitesCycles) {
  StaticScene scene = staticScene();
  for (const int k : {1, -4, 5, -7, 6, 0}) scene.fdmaWavelengths.push_back(constants::kSpeedOfLight / (1602.0e6 + 0.5625e6 * k));
  const graph::Session session = staticSession(scene, {{4, 2, 3.0, false}, {7, 0, -2.0, false}, {6, 3, 5.0, true}}, 10, 8);
  const graph::ImuSession imu = staticImu(scene, 9.0);
  graph::SessionProblemOptions options;
  options.imu = &imu;
  graph::SessionProblem problem(session, options);
  for (auto& x : problem.states()) {
    Eigen::Map<Eigen::Vector3d>(x.position) = scene.imuPosition;
    Eigen::Map<Eigen::Vector3d>(x.velocity).setZero();
    Eigen::Map<Eigen::Vector4d>(x.attitude) = Eigen::Quaterniond::Identity().coeffs();
    Eigen::Map<ins::ImuBias>(x.bias).setZero();
  }
  const graph::ImuInnovationOptions screen;
  for (const auto& d : graph::imuInnovations(problem, screen)) {
    const auto indexOf = [&](const gnss::SatId& sat) {
      return static_cast<std::size_t>(std::find(scene.sats.begin(), scene.sats.end(), sat) - scene.sats.begin());
    };
    const std::size_t i = indexOf(d.sat), pivot = indexOf(d.pivot);
    ASSERT_LT(i, scene.sats.size());
    ASSERT_LT(pivot, scene.sats.size());
    EXPECT_DOUBLE_EQ(d.wavelength, scene.fdmaWavelengths[i]);
    EXPECT_DOUBLE_EQ(d.pivotWavelength, scene.fdmaWavelengths[pivot]);
    if (d.epoch != 4 && d.epoch != 6 && d.epoch != 7) {
      EXPECT_LT(std::abs(d.innovation), 1e-4) << "epoch " << d.epoch;
    }
  }
  const std::vector<SlipCandidate> found = graph::screenImuInnovations(problem, screen);
  ASSERT_EQ(found.size(), 3u);
  std::map<int, SlipCandidate> byEpoch;
  for (const auto& c : found) byEpoch[c.epoch] = c;
  const std::map<int, std::pair<std::size_t, double>> expected{{4, {2, 3.0}}, {6, {3, 5.0}}, {7, {0, -2.0}}};
  for (const auto& [epoch, e] : expected) {
    ASSERT_TRUE(byEpoch.count(epoch)) << "epoch " << epoch;
    EXPECT_EQ(problem.arcs()[byEpoch[epoch].arc].sat, scene.sats[e.first]) << "epoch " << epoch;
    EXPECT_NEAR(byEpoch[epoch].jumpCycles, e.second, 1e-3) << "epoch " << epoch;
  }
}

// ---- sim_drive_a: a float solve per IMU selection, once, scored against slips_truth.csv. ----

struct FloatSolve {
  io::SolveConfig config;
  graph::Session session;
  graph::ImuSession imu;
  std::unique_ptr<graph::SessionProblem> problem;
};

// What runSolve does before building the problem (solve_run.cpp keeps these two steps private):
// the GNSS epochs inside the IMU span, IMU-only states in the GNSS gaps.
void prepareImuSession(graph::Session& session, const graph::ImuSession& imu, double maxBridgeS) {
  std::vector<graph::SessionEpoch> out;
  for (auto& e : session.epochs) {
    if (e.time - imu.first() < 0.0 || imu.last() - e.time < 0.0) continue;
    if (!out.empty()) {
      const graph::SessionEpoch& a = out.back();
      const double gap = e.time - a.time;
      const int missing = static_cast<int>(std::lround(gap / session.interval)) - 1;
      for (int m = 1; missing > 0 && gap <= maxBridgeS && m <= missing; ++m) {
        graph::SessionEpoch b;
        b.time = a.time + m * session.interval;
        b.sppPosition = a.sppPosition + (b.time - a.time) / gap * (e.sppPosition - a.sppPosition);
        b.imuOnly = true;
        out.push_back(b);
      }
    }
    out.push_back(std::move(e));
  }
  session.epochs = std::move(out);
}

// The float stages of the batch smoother (batch_smoother.cpp, steps 1-2).
std::unique_ptr<FloatSolve> floatSolve(const std::string& dir, const std::string& select) {
  const std::filesystem::path work = std::filesystem::temp_directory_path() / "slipguard_tests" / "ImuInnovationScreen" / select;
  std::filesystem::create_directories(work);
  writeFile((work / "solve.yaml").string(), "rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                                "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\nimu: " + dir + "/imu.csv\ncluster: " +
                                                dir + "/cluster.yaml\nimu_select: " + select + "\n");
  auto s = std::make_unique<FloatSolve>();
  s->config = io::readSolveConfig((work / "solve.yaml").string());
  WarningLog warnings;
  warnings.setSink(nullptr);
  s->session = graph::readSession(s->config, warnings);
  s->imu = graph::readImuSession(s->config, warnings);
  prepareImuSession(s->session, s->imu, s->config.maxImuBridgeSeconds);
  graph::SmootherOptions options = graph::smootherOptions(s->config, s->session.interval);
  options.problem.imu = &s->imu;
  s->problem = std::make_unique<graph::SessionProblem>(s->session, options.problem);
  s->problem->setRobust(false);
  s->problem->solve(options.maxIterations);
  s->problem->repreintegrate();
  s->problem->setRobust(true);
  s->problem->solve(options.maxIterations);
  if (s->problem->repreintegrate() > 0) s->problem->solve(options.maxIterations);
  return s;
}

const FloatSolve& solved(const std::string& dir, const std::string& select) {
  static std::map<std::string, std::unique_ptr<FloatSolve>> cache;
  auto& s = cache[select];
  if (!s) s = floatSolve(dir, select);
  return *s;
}

struct TruthSlip {
  GpsTime time;
  gnss::SatId sat;
  std::string signal;
  long cycles = 0;
  bool lli = false, injected = false;
};

std::vector<TruthSlip> readSlipsTruth(const std::string& path) {
  std::vector<TruthSlip> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // gpst,sat,signal,cycles,lli,kind
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[6];
    for (auto& x : f) std::getline(ss, x, ',');
    TruthSlip t;
    t.time = GpsTime::parse(f[0]);
    t.sat = gnss::SatId::parse(f[1]);
    t.signal = f[2];
    t.cycles = std::stol(f[3]);
    t.lli = f[4] == "1";
    t.injected = f[5] == "injected";
    out.push_back(t);
  }
  return out;
}

struct DriveScore {
  std::map<std::string, int> injected, testable, detected, exactJump;  // by size bin
  int candidates = 0, falseAlarms = 0, innovations = 0, slipFree = 0;
  double rms = 0, beyondThreshold = 0, worst = 0;
  double positionShare = 0, attitudeShare = 0;  // mean share of q on slip-free DDs
  double medianSigmaCycles = 0;                  // sqrt(q) / lambda on slip-free DDs
  double carrierResidualRms = 0;                 // normalised DD carrier residuals of the float solve
  int onPivot = 0, onNewArc = 0;                 // detections of a pivot's slip, on an arc already broken
};

std::string sizeBin(long cycles) {
  const long a = std::abs(cycles);
  return a == 1 ? "1" : a == 2 ? "2" : a <= 5 ? "3-5" : ">5";
}

DriveScore scoreDrive(const FloatSolve& s, const std::vector<TruthSlip>& truth, const graph::ImuInnovationOptions& options) {
  const auto& problem = *s.problem;
  const auto& epochs = s.session.epochs;
  auto epochOf = [&](const GpsTime& t) {
    for (std::size_t k = 0; k < epochs.size(); ++k)
      if (std::abs(epochs[k].time - t) < 1e-3 && !epochs[k].imuOnly) return static_cast<int>(k);
    return -1;
  };
  using Key = std::tuple<int, gnss::SatId, std::string>;
  std::map<Key, const TruthSlip*> jumps;  // every truth row (reacquisitions too) by epoch
  for (const auto& t : truth)
    if (const int k = epochOf(t.time); k >= 0) jumps[{k, t.sat, t.signal}] = &t;

  const std::vector<ImuInnovation> all = graph::imuInnovations(problem, options);
  const std::vector<SlipCandidate> found = graph::screenImuInnovations(problem, options);
  const double z = twoSidedNormalQuantile(options.falseAlarm);
  DriveScore score;
  for (const std::string bin : {"1", "2", "3-5", ">5"})
    score.injected[bin] = score.testable[bin] = score.detected[bin] = score.exactJump[bin] = 0;
  score.innovations = static_cast<int>(all.size());
  score.candidates = static_cast<int>(found.size());
  std::set<Key> tested, flagged, pivots;
  std::vector<double> sigmaCycles;
  double sum2 = 0;
  for (const auto& d : all) {
    tested.insert({d.epoch, d.sat, d.code});
    tested.insert({d.epoch, d.pivot, d.code});
    pivots.insert({d.epoch, d.pivot, d.code});
    if (jumps.count({d.epoch, d.sat, d.code}) || jumps.count({d.epoch, d.pivot, d.code}) || d.arcBreaks ||
        d.pivotArcBreaks)
      continue;
    const double n = d.normalized();
    sum2 += n * n;
    score.beyondThreshold += std::abs(n) > z;
    score.worst = std::max(score.worst, std::abs(n));
    score.positionShare += d.positionVariance / d.variance();
    score.attitudeShare += d.attitudeVariance / d.variance();
    sigmaCycles.push_back(std::sqrt(d.variance()) / d.wavelength);
    ++score.slipFree;
  }
  std::nth_element(sigmaCycles.begin(), sigmaCycles.begin() + score.slipFree / 2, sigmaCycles.end());
  score.medianSigmaCycles = sigmaCycles[static_cast<std::size_t>(score.slipFree / 2)];
  double carrier2 = 0;
  int carriers = 0;
  for (const auto& f : problem.factors()) {
    if (f.kind != graph::FactorKind::Carrier) continue;
    const graph::FactorResidual r = problem.evaluate(f);
    if (r.weight < 0.5) continue;
    carrier2 += r.normalized * r.normalized;
    ++carriers;
  }
  score.carrierResidualRms = std::sqrt(carrier2 / carriers);
  score.rms = std::sqrt(sum2 / score.slipFree);
  score.beyondThreshold /= score.slipFree;
  score.positionShare /= score.slipFree;
  score.attitudeShare /= score.slipFree;
  std::map<Key, double> jumpOf;
  std::set<Key> newArc;
  for (const auto& c : found) {
    const graph::AmbiguityArc& arc = problem.arcs()[c.arc];
    const Key key{c.epoch, arc.sat, arc.code};
    flagged.insert(key);
    jumpOf[key] = c.jumpCycles;
    if (arc.firstEpoch == c.epoch) newArc.insert(key);
    score.falseAlarms += jumps.count(key) == 0;
  }
  for (const auto& t : truth) {
    if (!t.injected) continue;
    const std::string bin = sizeBin(t.cycles);
    ++score.injected[bin];
    const Key key{epochOf(t.time), t.sat, t.signal};
    if (!tested.count(key)) continue;
    ++score.testable[bin];
    if (!flagged.count(key)) continue;
    ++score.detected[bin];
    score.onPivot += pivots.count(key) > 0;
    score.onNewArc += newArc.count(key) > 0;
    score.exactJump[bin] += std::lround(jumpOf[key]) == t.cycles;
  }
  return score;
}

void print(const std::string& name, const DriveScore& s) {
  std::cout << name << ": " << s.innovations << " DD innovations, " << s.candidates << " candidates, " << s.falseAlarms
            << " false alarms (" << 1e4 * s.falseAlarms / s.innovations << " per 10^4 DDs)\n";
  for (const std::string bin : {"1", "2", "3-5", ">5"})
    std::cout << "  slips of " << bin << " cycles: " << s.injected.at(bin) << " injected, " << s.testable.at(bin)
              << " testable, " << s.detected.at(bin) << " detected, " << s.exactJump.at(bin) << " with the exact jump\n";
  std::cout << "  slip-free DDs: " << s.slipFree << ", normalised innovation rms " << s.rms << ", worst " << s.worst
            << ", beyond the threshold " << 100 * s.beyondThreshold << " %; share of q: position " << s.positionShare
            << ", attitude via the lever arm " << s.attitudeShare << "; median sqrt(q) " << s.medianSigmaCycles
            << " cycles\n  detections of a pivot's slip " << s.onPivot << ", on an arc the session had already broken "
            << s.onNewArc << "; float solve's normalised DD carrier residuals rms " << s.carrierResidualRms << "\n";
}

// Across the GNSS gaps (the 8 s tunnel, the 2 s bridge: every satellite comes back with a new
// ambiguity), where the IMU carries the state alone: how many DD jumps the innovation gets to
// the integer, against J_sat - J_pivot of slips_truth.csv.
struct GapScore {
  int dds = 0, exact = 0;
  double rms = 0, positionShare = 0;  // of (d - lambda J) / sqrt(q), and of q
};

GapScore scoreGaps(const FloatSolve& s, const std::vector<TruthSlip>& truth) {
  graph::ImuInnovationOptions options;
  options.maxInterval = 10.0;
  std::map<std::tuple<GpsTime, gnss::SatId, std::string>, long> jump;
  for (const auto& t : truth) jump[{t.time, t.sat, t.signal}] += t.cycles;
  auto jumpOf = [&](const GpsTime& t, const gnss::SatId& sat, const std::string& code) {
    const auto it = jump.find({t, sat, code});
    return it == jump.end() ? 0L : it->second;
  };
  GapScore g;
  double sum2 = 0;
  for (const auto& d : graph::imuInnovations(*s.problem, options)) {
    const GpsTime t = s.session.epochs[static_cast<std::size_t>(d.epoch)].time;
    if (t - s.session.epochs[static_cast<std::size_t>(d.previousEpoch)].time < 1.5) continue;
    const long expected = jumpOf(t, d.sat, d.code) - jumpOf(t, d.pivot, d.code);
    g.exact += std::lround(d.innovation / d.wavelength) == expected;
    const double n = (d.innovation - d.wavelength * static_cast<double>(expected)) / std::sqrt(d.variance());
    sum2 += n * n;
    g.positionShare += d.positionVariance / d.variance();
    ++g.dds;
  }
  g.rms = std::sqrt(sum2 / g.dds);
  g.positionShare /= g.dds;
  return g;
}

class ImuInnovationDrive : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = sharedData("sim_drive_a");
    if (dir_.empty()) GTEST_SKIP() << "shared data 'sim_drive_a' not found under " << sharedDataDir();
    truth_ = readSlipsTruth(dir_ + "/slips_truth.csv");
  }
  std::string dir_;
  std::vector<TruthSlip> truth_;
};

// Every injected slip (24, 32 carriers, 8 of them inside an arc the session kept open) is
// detected with its exact jump, by the cluster as by one MPU6050: at 1 s the IMU's share of q is
// 0.2 % (cluster) / 0.7 % (IMU 0), the carrier noise is the rest, and a 1-cycle slip is ~15 sigma
// (median sqrt(q) 0.068 cycles). Measured: 0 false alarms in 16186 DDs at 1e-4 per DD.
// Normalised innovation rms 0.544 on slip-free DDs, the same as the float solve's normalised
// carrier residuals (0.543): the configured carrier sigma (3 mm + 3 mm / sin el) is ~1.8x the
// simulator's, and q inherits that; the IMU part of q is not what makes it small.
void expectAllDetected(const DriveScore& s) {
  const std::map<std::string, int> injected{{"1", 13}, {"2", 2}, {"3-5", 9}, {">5", 8}};
  for (const auto& [bin, n] : injected) {
    EXPECT_EQ(s.injected.at(bin), n) << bin;
    EXPECT_EQ(s.testable.at(bin), n) << bin;
    EXPECT_EQ(s.detected.at(bin), n) << bin;
    EXPECT_EQ(s.exactJump.at(bin), n) << bin;
  }
  EXPECT_EQ(s.onPivot, 1);    // attributed to the pivot, not to the DDs of its set
  EXPECT_EQ(s.onNewArc, 24);  // LLI or geometry-free had already broken the arc
  EXPECT_LE(s.falseAlarms, 1);
  EXPECT_GT(s.slipFree, 16000);
  EXPECT_NEAR(s.rms, 0.544, 0.05);
  EXPECT_NEAR(s.rms, s.carrierResidualRms, 0.03);
  EXPECT_LT(s.worst, 3.0);
  EXPECT_LT(s.attitudeShare, 1e-4);  // the attitude through the 0.1 m lever arm does not matter
}

TEST_F(ImuInnovationDrive, ClusterDetectsEveryInjectedSlipWithItsJump) {
  const DriveScore s = scoreDrive(solved(dir_, "[0, 1, 2, 3]"), truth_, {});
  print("sim_drive_a cluster", s);
  expectAllDetected(s);
  EXPECT_NEAR(s.positionShare, 0.002, 0.001);
}

TEST_F(ImuInnovationDrive, OneImuDetectsEveryInjectedSlipWithItsJump) {
  const DriveScore s = scoreDrive(solved(dir_, "[0]"), truth_, {});
  print("sim_drive_a IMU 0", s);
  expectAllDetected(s);
  EXPECT_NEAR(s.positionShare, 0.0069, 0.002);
}

// Measured: 94 DDs across the gaps, all 94 jumps exact with either; the IMU's share of q is
// 0.35 (cluster) vs 0.51 (IMU 0); the normalised innovation less the true jump has rms 0.56 /
// 0.50: the preintegration covariance is wide for what the smoothed states leave (as
// solve_imu_test's gap test measures: errors ~0.23 of the error model's sigma). The solved state
// before a gap is smoothed with the data after it, so this is not a pure prediction.
TEST_F(ImuInnovationDrive, AcrossTheGnssGapsBothGetEveryJumpToTheInteger) {
  const GapScore cluster = scoreGaps(solved(dir_, "[0, 1, 2, 3]"), truth_);
  const GapScore single = scoreGaps(solved(dir_, "[0]"), truth_);
  for (const auto& [name, g] : {std::pair<std::string, GapScore>{"cluster", cluster}, {"IMU 0", single}}) {
    std::cout << name << " across the gaps: " << g.dds << " DDs, " << g.exact << " jumps exact, rms of the normalised "
              << "innovation less the true jump " << g.rms << ", position share of q " << g.positionShare << "\n";
    EXPECT_EQ(g.dds, 94) << name;
    EXPECT_EQ(g.exact, g.dds) << name;
    EXPECT_LT(g.rms, 0.7) << name;
  }
  EXPECT_NEAR(cluster.positionShare, 0.35, 0.05);
  EXPECT_NEAR(single.positionShare, 0.51, 0.05);
}

}  // namespace
}  // namespace slipguard::test
