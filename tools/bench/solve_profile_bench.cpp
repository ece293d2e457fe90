// Where a `slipguard solve` spends its solver time (issue 9's IMU solve, profiled): the session
// problem of each CONFIG is built as `solve` builds it and its stages are run as runBatchSmoother
// runs them (float, re-integration, float_robust, [re-integration, float_robust_reintegrated],
// fixing, fixed), each with Ceres' own timing split: residual evaluation, Jacobian evaluation
// (the autodiff cost functions, the quaternion manifold and the scatter into the Jacobian), linear
// solver (J^T J and the SuiteSparse Cholesky) and the rest of the minimizer.
// The Ceres options are those of SessionProblem::solve (src/graph/session_problem.cpp); keep them
// in step. The covariance (summary.json covariance_s) is not re-run here.
//
// Usage: solve_profile_bench [--full] [CONFIG.yaml ...]
//   without CONFIGs: ../shared/data/sim_drive_a GNSS-only, with the 4-IMU cluster and with IMU 0
//   (configs written to a temporary folder; nothing is written by the solve itself).
//   --full prints Ceres' FullReport of every stage.
#include "slipguard/graph/ambiguity_fixing.h"
#include "slipguard/graph/batch_smoother.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/graph/session_observations.h"
#include "slipguard/graph/session_problem.h"
#include "slipguard/io/solve_config.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace slipguard;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// With the options of SessionProblem::solve.
ceres::Solver::Summary solveStage(graph::SessionProblem& problem, int maxIterations) {
  const ceres::Solver::Options o = graph::SessionProblem::solverOptions(maxIterations);
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem.problem(), &summary);
  return summary;
}

struct Totals {
  double total = 0, residual = 0, jacobian = 0, linear = 0, preprocessor = 0;
  int iterations = 0, linearSolves = 0;
};

void printStage(const std::string& name, const ceres::Solver::Summary& s, Totals& t, bool full) {
  const double other = s.total_time_in_seconds - s.residual_evaluation_time_in_seconds -
                       s.jacobian_evaluation_time_in_seconds - s.linear_solver_time_in_seconds - s.preprocessor_time_in_seconds;
  std::printf("  %-26s %5d %8.3f %9.3f %9.3f %9.3f %9.3f %8.3f   %.0f residuals, %d parameters (%d effective)\n",
              name.c_str(), static_cast<int>(s.iterations.size()), s.total_time_in_seconds,
              s.residual_evaluation_time_in_seconds, s.jacobian_evaluation_time_in_seconds, s.linear_solver_time_in_seconds,
              s.preprocessor_time_in_seconds, other, static_cast<double>(s.num_residuals), s.num_parameters,
              s.num_effective_parameters);
  t.total += s.total_time_in_seconds;
  t.residual += s.residual_evaluation_time_in_seconds;
  t.jacobian += s.jacobian_evaluation_time_in_seconds;
  t.linear += s.linear_solver_time_in_seconds;
  t.preprocessor += s.preprocessor_time_in_seconds;
  t.iterations += static_cast<int>(s.iterations.size());
  t.linearSolves += s.num_linear_solves;
  if (full) std::printf("%s\n", s.FullReport().c_str());
}

void profile(const std::string& path, bool full) {
  const io::SolveConfig config = io::readSolveConfig(path);
  WarningLog warnings;
  warnings.setSink(nullptr);
  auto t = Clock::now();
  graph::Session session = graph::readSession(config, warnings);
  const double gnssRead = since(t);
  std::optional<graph::ImuSession> imu;
  double imuRead = 0;
  if (!config.imu.empty()) {
    t = Clock::now();
    imu = graph::readImuSession(config, warnings);
    imuRead = since(t);
    // As solve_run.cpp: only the GNSS epochs inside the IMU's span are solved.
    std::vector<graph::SessionEpoch> kept;
    for (auto& e : session.epochs)
      if (e.time - imu->first() >= 0.0 && imu->last() - e.time >= 0.0) kept.push_back(std::move(e));
    session.epochs = std::move(kept);
  }
  graph::SmootherOptions options = graph::smootherOptions(config, session.interval);
  if (imu) options.problem.imu = &*imu;
  t = Clock::now();
  graph::SessionProblem problem(session, options.problem);
  const double build = since(t);
  std::printf("\n%s: %zu epochs, %s; read GNSS %.3f s, IMU %.3f s (read + fusion + noise model), build %.3f s\n",
              path.c_str(), session.epochs.size(), imu ? ("IMU fused: " + std::to_string(imu->imusFused.size()) + " IMU(s)").c_str() : "GNSS-only",
              gnssRead, imuRead, build);
  std::printf("  %-26s %5s %8s %9s %9s %9s %9s %8s\n", "stage", "iter", "total_s", "resid_s", "jacob_s", "linsolv_s",
              "preproc_s", "other_s");
  Totals totals;
  problem.setRobust(false);
  printStage("float", solveStage(problem, options.maxIterations), totals, full);
  t = Clock::now();
  int reintegrated = problem.repreintegrate();
  double reintegrationS = since(t);
  problem.setRobust(true);
  printStage("float_robust", solveStage(problem, options.maxIterations), totals, full);
  if (problem.hasImu()) {
    t = Clock::now();
    const int again = problem.repreintegrate();
    reintegrationS += since(t);
    reintegrated += again;
    if (again > 0) printStage("float_robust_reintegrated", solveStage(problem, options.maxIterations), totals, full);
  }
  t = Clock::now();
  const graph::AmbiguityFixing fixing = graph::resolveBatchAmbiguities(problem, options.resolution);
  const double fixingS = since(t);
  if (fixing.fixed) {
    graph::holdFixedAmbiguities(problem, fixing);
    printStage("fixed", solveStage(problem, options.maxIterations), totals, full);
  }
  const double other = totals.total - totals.residual - totals.jacobian - totals.linear - totals.preprocessor;
  std::printf("  %-26s %5d %8.3f %9.3f %9.3f %9.3f %9.3f %8.3f   (%d linear solves)\n", "all stages", totals.iterations,
              totals.total, totals.residual, totals.jacobian, totals.linear, totals.preprocessor, other, totals.linearSolves);
  if (totals.total > 0)
    std::printf("  split of the solver time: Jacobian evaluation %.0f %%, residual evaluation %.0f %%, linear solver %.0f %%, "
                "preprocessor %.0f %%, other %.0f %%\n",
                100 * totals.jacobian / totals.total, 100 * totals.residual / totals.total, 100 * totals.linear / totals.total,
                100 * totals.preprocessor / totals.total, 100 * other / totals.total);
  if (totals.iterations > 0)
    std::printf("  per iteration: Jacobian %.2f ms, linear solve %.2f ms\n", 1e3 * totals.jacobian / totals.iterations,
                1e3 * totals.linear / std::max(1, totals.linearSolves));
  std::printf("  ambiguity fixing (LAMBDA with the batch covariance) %.3f s%s; re-integration %.3f s (%d intervals)\n",
              fixingS, fixing.fixed ? "" : (" (not fixed: " + fixing.reason + ")").c_str(), reintegrationS, reintegrated);
  std::printf("RESULT %s.stages_total_s %.4g\nRESULT %s.jacobian_s %.4g\nRESULT %s.residual_s %.4g\nRESULT %s.linear_solver_s %.4g\n"
              "RESULT %s.fixing_s %.4g\n",
              path.c_str(), totals.total, path.c_str(), totals.jacobian, path.c_str(), totals.residual, path.c_str(),
              totals.linear, path.c_str(), fixingS);
}

}  // namespace

int main(int argc, char** argv) {
  bool full = false;
  std::vector<std::string> configs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--full") full = true;
    else if (a == "-h" || a == "--help") {
      std::printf("usage: solve_profile_bench [--full] [CONFIG.yaml ...]\n");
      return 0;
    } else configs.push_back(a);
  }
  if (configs.empty()) {
    std::string data = SLIPGUARD_SHARED_DATA_DIR;
    if (const char* env = std::getenv("SLIPGUARD_SHARED_DATA")) data = env;
    const fs::path d = fs::path(data) / "sim_drive_a";
    if (!fs::exists(d / "rover.obs")) {
      std::fprintf(stderr, "solve_profile_bench: %s not found; give CONFIG.yaml files\n", d.string().c_str());
      return 2;
    }
    const fs::path dir = fs::temp_directory_path() / "slipguard_solve_profile_bench";
    fs::create_directories(dir);
    const std::string common = "rover: " + (d / "rover.obs").string() + "\nbase: " + (d / "base.obs").string() + "\nnav: [" +
                               (d / "brdc.nav").string() + "]\nbase_position: header\nsystems: [G, E, C]\nfrequencies: 2\nelevation_mask_deg: 15\n" +
                               "output_dir: " + (dir / "out").string() + "\n";
    const std::string imu = "imu: " + (d / "imu.csv").string() + "\ncluster: " + (d / "cluster.yaml").string() + "\n";
    std::ofstream(dir / "sim_drive_a_gnss.yaml") << common;
    std::ofstream(dir / "sim_drive_a_4imu.yaml") << common << imu;
    std::ofstream(dir / "sim_drive_a_imu0.yaml") << common << imu << "imu_select: [0]\n";
    for (const char* n : {"sim_drive_a_gnss.yaml", "sim_drive_a_4imu.yaml", "sim_drive_a_imu0.yaml"})
      configs.push_back((dir / n).string());
  }
  try {
    for (const auto& c : configs) profile(c, full);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "solve_profile_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
