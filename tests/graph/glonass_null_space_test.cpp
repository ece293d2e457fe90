// The SD ambiguity null space with a GLONASS (FDMA) group, on the first 30 epochs of
// nagoya_static (GPS + GLONASS, L1): without the ambiguity priors the data leave GPS's common
// shift in cycles and GLONASS's common shift in metres (N_i + d / lambda_i) unobservable, while a
// common shift of GLONASS in cycles is seen (the wavelengths differ); with the weak priors of
// the session problem the normal equations are positive definite, their smallest eigenvalue
// that of the priors' information.
#include "slipguard/gnss/types.h"
#include "slipguard/graph/batch_smoother.h"
#include "slipguard/graph/session_problem.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <iostream>

namespace slipguard::test {
namespace {

struct Jacobians {
  Eigen::MatrixXd withPriors, dataOnly;
  std::map<const double*, Eigen::Index> column;
};

Eigen::MatrixXd dense(const ceres::CRSMatrix& crs) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int i = 0; i < crs.num_rows; ++i)
    for (int k = crs.rows[i]; k < crs.rows[i + 1]; ++k) J(i, crs.cols[k]) = crs.values[k];
  return J;
}

Jacobians jacobiansOf(graph::SessionProblem& problem) {
  ceres::Problem& p = problem.problem();
  ceres::Problem::EvaluateOptions options;
  p.GetParameterBlocks(&options.parameter_blocks);
  Jacobians out;
  Eigen::Index at = 0;
  for (double* block : options.parameter_blocks) out.column[block] = at, at += p.ParameterBlockSize(block);
  ceres::CRSMatrix crs;
  p.Evaluate(options, nullptr, nullptr, nullptr, &crs);
  out.withPriors = dense(crs);
  for (const auto& f : problem.factors())
    if (f.kind != graph::FactorKind::AmbiguityPrior) options.residual_blocks.push_back(f.block);
  p.Evaluate(options, nullptr, nullptr, nullptr, &crs);
  out.dataOnly = dense(crs);
  return out;
}

TEST(GlonassNullSpace, MetreShiftIsTheNullSpaceAndThePriorsRemoveIt) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string scratch = testSubfolder("gr");
  writeFile(scratch + "/solve.yaml", nagoyaYaml(dir, "[G, R]", 1));
  const io::SolveConfig config = io::readSolveConfig(scratch + "/solve.yaml");
  WarningLog warnings;
  warnings.setSink(nullptr);
  graph::Session session = graph::readSession(config, warnings);
  session.epochs.resize(30);
  const graph::SmootherOptions options = graph::smootherOptions(config, session.interval);
  graph::SessionProblem problem(session, options.problem);
  const Jacobians J = jacobiansOf(problem);
  const Eigen::Index n = J.dataOnly.cols();

  // Directions of the arcs: GPS +1 cycle each, GLONASS +1 cycle each, GLONASS +1 m each.
  Eigen::VectorXd gpsCycles = Eigen::VectorXd::Zero(n), glonassCycles = gpsCycles, glonassMetres = gpsCycles;
  std::set<int> channelsSeen;
  int glonassArcs = 0;
  for (const auto& arc : problem.arcs()) {
    const Eigen::Index c = J.column.at(&arc.value);
    if (arc.sat.system == gnss::GnssSystem::Gps) gpsCycles(c) = 1.0;
    if (arc.sat.system != gnss::GnssSystem::Glonass) continue;
    ++glonassArcs;
    glonassCycles(c) = 1.0;
    glonassMetres(c) = 1.0 / arc.wavelength;
    channelsSeen.insert(static_cast<int>(std::lround(arc.wavelength * 1e6)));
  }
  ASSERT_GE(glonassArcs, 4);
  ASSERT_GE(channelsSeen.size(), 4u);  // arcs on several channels: wavelengths differ
  // One cycle of one GLONASS arc moves its DDs by about lambda / sigma ~ 30 (whitened).
  const double gpsShift = (J.dataOnly * gpsCycles).norm(), glonassMetreShift = (J.dataOnly * glonassMetres).norm();
  const double glonassCycleShift = (J.dataOnly * glonassCycles).norm();
  std::cout << "|J u|: GPS 1 cycle each " << gpsShift << ", GLONASS 1 m each " << glonassMetreShift
            << ", GLONASS 1 cycle each " << glonassCycleShift << " (" << glonassArcs << " GLONASS arcs)\n";
  EXPECT_LT(gpsShift, 1e-6);
  EXPECT_LT(glonassMetreShift, 1e-6);
  EXPECT_GT(glonassCycleShift, 0.1);

  // With the priors (sigma 100 cycles): positive definite; the null directions get the prior's
  // information 1e-4 per cycle^2, the smallest eigenvalue of all.
  const Eigen::MatrixXd H = J.withPriors.transpose() * J.withPriors;
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  EXPECT_EQ(llt.info(), Eigen::Success);
  const Eigen::VectorXd eigen = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues();
  const double prior = 1.0 / (options.problem.ambiguityPriorSigma * options.problem.ambiguityPriorSigma);
  std::cout << "H: smallest eigenvalue " << eigen(0) << " (prior information " << prior << "), largest " << eigen(n - 1) << "\n";
  EXPECT_GT(eigen(0), 0.5 * prior);
  const double metreDirection = glonassMetres.dot(H * glonassMetres) / glonassMetres.squaredNorm();
  EXPECT_NEAR(metreDirection, prior, 1e-3 * prior);
  // Without them the data alone are singular in (at least) those two directions.
  const Eigen::VectorXd dataEigen =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(J.dataOnly.transpose() * J.dataOnly).eigenvalues();
  EXPECT_LT(dataEigen(1), 1e-9 * dataEigen(n - 1));
}

}  // namespace
}  // namespace slipguard::test
