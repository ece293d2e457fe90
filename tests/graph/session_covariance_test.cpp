// The sparse covariance in time order (graph/sparse_covariance.h) on real session problems,
// against ceres::Covariance (sparse QR) on the same problem: nagoya_static GNSS-only and
// sim_drive_a with an IMU (attitude on its manifold, biases), solved float; the epochs'
// position, attitude and bias blocks and the arcs' joint covariance agree, and the time order
// keeps the factor a band (its pattern grows with the epochs, not their square).
#include "slipguard/graph/session_problem.h"
#include "slipguard/graph/sparse_covariance.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <iostream>

namespace slipguard::test {
namespace {

struct Solved {
  io::SolveConfig config;
  graph::Session session;
  std::optional<graph::ImuSession> imu;
  std::unique_ptr<graph::SessionProblem> problem;
};

std::unique_ptr<Solved> solvedFloat(const std::string& yaml, const std::string& name, std::size_t epochs) {
  const std::string scratch = testSubfolder(name);
  writeFile(scratch + "/solve.yaml", yaml);
  auto s = std::make_unique<Solved>();
  s->config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  s->session = graph::readSession(s->config, warnings);
  s->session.epochs.resize(std::min(epochs, s->session.epochs.size()));
  graph::SmootherOptions options = graph::smootherOptions(s->config, s->session.interval);
  if (!s->config.imu.empty()) {
    s->imu = graph::readImuSession(s->config, warnings);
    options.problem.imu = &*s->imu;
  }
  s->problem = std::make_unique<graph::SessionProblem>(s->session, options.problem);
  s->problem->setRobust(true);
  s->problem->solve();
  return s;
}

// Relative difference of two covariance blocks.
double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

void expectSameAsCeres(graph::SessionProblem& problem, int margin) {
  std::vector<const double*> wanted;
  std::vector<const double*> arcs;
  const auto& states = problem.states();
  for (const std::size_t k : {std::size_t{0}, states.size() / 2, states.size() - 1}) {
    wanted.push_back(states[k].position);
    if (problem.hasImu()) wanted.push_back(states[k].attitude), wanted.push_back(states[k].bias);
  }
  for (std::size_t i = 0; i < problem.arcs().size(); i += 3) arcs.push_back(problem.ambiguity(static_cast<int>(i)));
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const double* b : wanted) pairs.emplace_back(b, b);
  for (std::size_t a = 0; a < arcs.size(); ++a)
    for (std::size_t b = a; b < arcs.size(); ++b) pairs.emplace_back(arcs[a], arcs[b]);
  ceres::Covariance::Options o;
  o.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance reference(o);
  ASSERT_TRUE(reference.Compute(pairs, &problem.problem()));

  std::map<int, int> keepUntil;  // every arc kept `margin` epochs past its end
  for (std::size_t i = 0; i < problem.arcs().size(); ++i)
    keepUntil[static_cast<int>(i)] = problem.arcs()[static_cast<int>(i)].lastEpoch + margin;
  const graph::SparseCovariance covariance(problem.problem(), graph::timeOrder(problem, keepUntil));
  ASSERT_TRUE(covariance.ok());
  double worstState = 0;
  for (const double* b : wanted) {
    const int n = problem.problem().ParameterBlockTangentSize(b);
    Eigen::MatrixXd expected(n, n);
    reference.GetCovarianceBlockInTangentSpace(b, b, expected.data());
    worstState = std::max(worstState, relative(covariance.block(b, b), expected));
  }
  Eigen::MatrixXd expected(arcs.size(), arcs.size());
  reference.GetCovarianceMatrix(arcs, expected.data());
  const Eigen::MatrixXd mine = covariance.matrix(arcs);
  const double arcsRelative = relative(mine, expected);
  // The differences of arcs of one system and band (what LAMBDA sees): the common shift
  // (sigma ~100 cycles, the priors') cancels, the rest must agree as well.
  std::vector<std::pair<Eigen::Index, Eigen::Index>> differences;
  for (std::size_t a = 0; a < arcs.size(); ++a)
    for (std::size_t b = a + 1; b < arcs.size(); ++b)
      if (problem.arcs()[static_cast<int>(3 * a)].group() == problem.arcs()[static_cast<int>(3 * b)].group())
        differences.emplace_back(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(differences.size()), mine.rows());
  for (std::size_t k = 0; k < differences.size(); ++k)
    D(static_cast<Eigen::Index>(k), differences[k].first) = 1, D(static_cast<Eigen::Index>(k), differences[k].second) = -1;
  const double ddRelative = relative(D * mine * D.transpose(), D * expected * D.transpose());
  std::cout << "dd " << ddRelative << " (" << differences.size() << " differences)\n";
  EXPECT_LT(ddRelative, 2e-8);
  std::cout << "margin " << margin << ": states " << worstState << ", arcs " << arcsRelative << " relative, "
            << covariance.solvedColumns() << " columns solved\n";
  EXPECT_LT(worstState, 5e-7);
  EXPECT_LT(arcsRelative, 1e-6);
}

TEST(SessionCovariance, NagoyaGnssOnlyEqualsCeresCovariance) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const auto s = solvedFloat("rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                 "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\nsystems: [G, E, C, J]\n",
                             "nagoya", 60);
  for (const int margin : {0, 10}) expectSameAsCeres(*s->problem, margin);
  // The band: the pattern per epoch stays that of a short session (x 1.15 for the arcs' ends).
  const auto shorter = solvedFloat("rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                       "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\nsystems: [G, E, C, J]\n",
                                   "nagoya_short", 30);
  const graph::SparseCovariance a(shorter->problem->problem(), graph::timeOrder(*shorter->problem));
  const graph::SparseCovariance b(s->problem->problem(), graph::timeOrder(*s->problem));
  EXPECT_LT(static_cast<double>(b.patternSize()) / static_cast<double>(a.patternSize()), 2.0 * 1.15);
}

TEST(SessionCovariance, SimDriveWithImuEqualsCeresCovariance) {
  SLIPGUARD_REQUIRE_SHARED(dir, "sim_drive_a");
  const auto s = solvedFloat("rover: " + dir + "/rover.obs\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                 "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\nimu: " + dir + "/imu.csv\ncluster: " + dir +
                                 "/cluster.yaml\nimu_select: [0]\n",
                             "sim_imu", 60);
  ASSERT_TRUE(s->problem->hasImu());
  for (const int margin : {0, 10}) expectSameAsCeres(*s->problem, margin);
}

}  // namespace
}  // namespace slipguard::test
