#pragma once
// The batch smoother (`mode: batch`): the whole session as one problem.
//   1. float solve, plain least squares from the SPP states and phase-minus-code ambiguities;
//   2. float solve again with the robust losses (code Huber, carrier Cauchy), from there;
//   2b. the slip stage (slip_stage.h): slips found in the residuals and the flagged breaks
//      repaired or kept as new arcs; the problem is rebuilt on the repaired carriers;
//   3. integer resolution of the DD ambiguities with the batch's marginal covariance;
//   4. the fixed DDs held, the problem re-solved, and the held set checked (hold_check.h): the
//      holds of a decision block whose cost rise the fit to its integers does not explain are
//      released and the problem solved again, until the set passes;
//   5. per epoch: fixed (Q=1) where held carrier DDs that agree with the fixed solution
//      (|normalised residual| <= 4) observe it, of more than `minFixedPerEpoch` satellites
//      (references included) or of every satellite whose DDs may be fixed (a blockage that leaves
//      few satellites, all held), no hold released by the check observes it, and the fixed
//      position's 3D sigma is at most `maxFixedSigma`; float (Q=2) where carriers observe it,
//      else code-only (Q=4, DGNSS); sigmas from the marginal covariance. The epoch's ratio is the
//      smallest of the decisions that fixed its held DDs.
// A stage that does not converge is reported (SmootherResult::converged) and no epoch is then
// called fixed: a fix claimed from an unfinished solve would be worse than a float.
#include "slipguard/core/warnings.h"
#include "slipguard/graph/ambiguity_fixing.h"
#include "slipguard/graph/hold_check.h"
#include "slipguard/graph/session_problem.h"
#include "slipguard/graph/slip_stage.h"
#include "slipguard/io/solve_config.h"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace slipguard::graph {

struct EpochSolution {
  GpsTime time;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // antenna, ECEF
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Matrix3d positionCovariance = Eigen::Matrix3d::Zero();  // ECEF, marginal of the batch
  int quality = 2;        // 1 fix, 2 float, 4 code only, 7 IMU only in a GNSS gap (RTKLIB's Q, 7 = dead reckoning)
  int satellites = 0;     // satellites in the epoch's double differences (references included)
  int carrierDds = 0, fixedDds = 0;
  double ratio = 0;
  // IMU sessions: the board's attitude body->ECEF and the fused IMU's biases.
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  ins::ImuBias bias = ins::ImuBias::Zero();
  Eigen::Matrix3d attitudeCovariance = Eigen::Matrix3d::Zero();  // rad^2, rotation in the ECEF frame
  Eigen::Matrix<double, 6, 6> biasCovariance = Eigen::Matrix<double, 6, 6>::Zero();
};

struct SolverStage {
  std::string name;
  int iterations = 0;
  bool converged = false;
  double initialCost = 0, finalCost = 0, seconds = 0;
  std::string message;
};

struct SmootherResult {
  std::vector<EpochSolution> epochs;
  AmbiguityFixing fixing;
  std::vector<SolverStage> stages;
  bool converged = true;  // every stage converged
  bool covarianceComputed = true;  // the positions' marginal covariance (else no epoch is fixed)
  std::size_t outliersDownWeighted = 0;  // code/carrier/Doppler factors with robust weight < 0.5
  double covarianceSeconds = 0;
  double buildSeconds = 0;  // building the first problem (the slip stage's rebuilds are in its own time)
  int repreintegrated = 0;  // IMU intervals integrated again at a new bias
  bool imu = false;         // the states carry attitude and biases
  SlipStageResult slips;
  HoldCheckResult holds;
  AtmosphereModel atmosphere;  // what was estimated
};

struct SmootherOptions {
  SessionProblemOptions problem;
  // The atmosphere to estimate; runBatchSmoother chooses problem.atmosphere from these and the
  // session's baseline (graph/atmosphere_model.h).
  IonosphereMode ionosphere = IonosphereMode::Off;
  TroposphereMode troposphere = TroposphereMode::Model;
  SlipStageOptions slips;
  gnss::AmbiguityResolutionOptions resolution;
  int minFixedPerEpoch = 4;
  double fixedResidualLimit = 4.0;  // sigmas
  double maxFixedSigma = 0.05;      // m, 3D position sigma of a fixed epoch
  int maxIterations = 200;          // per stage
  HoldCheckOptions holds;
  // Test hook: sees (and may change) the fixed set before it is held (a test forces a wrong
  // integer to show that the hold check releases it).
  std::function<void(AmbiguityFixing&)> afterFixing;
};

/// Epochs by quality: fixed (Q=1), float (Q=2), code only (Q=4).
struct EpochCounts {
  std::size_t fixed = 0, floating = 0, codeOnly = 0, bridged = 0;
};
EpochCounts countEpochs(const std::vector<EpochSolution>& epochs);

SmootherOptions smootherOptions(const io::SolveConfig& config, double interval);

/// Runs steps 1-5 on `session`: builds `problem` (which keeps the final state, for the residual
/// dump); the slip stage edits the session's carriers (repairs) and rebuilds the problem.
SmootherResult runBatchSmoother(Session& session, std::unique_ptr<SessionProblem>& problem,
                                const SmootherOptions& options, const io::ProgressFn& progress = {});

}  // namespace slipguard::graph
