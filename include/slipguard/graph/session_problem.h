#pragma once
// The whole session as one Ceres problem (batch mode): a navigation state per GNSS epoch,
// one float SD ambiguity per arc, and the factors of factors/ between them:
//   DD pseudorange (Huber) and DD carrier (Cauchy) per satellite pair and epoch,
//   DD Doppler per satellite pair and epoch (velocity),
//   between consecutive states: white-noise-acceleration motion (GNSS-only), or, with an IMU
//   session, a preintegrated IMU factor and a bias random walk; the GNSS factors then carry the
//   antenna lever arm (the states are at the fused IMU) and the first state has weak priors on
//   its attitude and biases (a heading the data never observes stays defined),
//   a weak prior on every SD ambiguity: the common shift of all SD ambiguities of a system and
//   signal is unobservable in double differences (for GLONASS FDMA the common shift in metres,
//   N_i + c / lambda_i); the prior (sigma 100 cycles, centred at phase - code) pins it without
//   biasing any double difference measurably,
//   and hold factors for double differences fixed at integers.
// Each factor is recorded (kind, epoch, satellites, signal, arcs) for the residual dump and the
// epoch-level decisions. The problem stays banded in time: every factor touches the states of
// one or two consecutive epochs and the arcs observed there.
#include "slipguard/graph/ambiguity_arc.h"
#include "slipguard/graph/atmosphere_model.h"
#include "slipguard/graph/atmosphere_states.h"
#include "slipguard/graph/epoch_factors.h"
#include "slipguard/graph/imu_alignment.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/graph/session_observations.h"
#include "slipguard/io/progress.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <memory>
#include <string>
#include <vector>

namespace slipguard::graph {

struct SessionProblemOptions {
  double motionQHorizontal = 1.0, motionQVertical = 0.1;  // m^2/s^3
  double maxGapSeconds = 1.5;
  double ambiguityPriorSigma = 100.0;  // cycles
  double codeHuberK = 3.0;             // in sigmas
  double carrierCauchyC = 3.0;         // in sigmas
  double dopplerHuberK = 3.0;
  double holdSigma = 1e-3;             // cycles
  // IMU session (nullptr: GNSS-only). It must outlive the problem.
  const ImuSession* imu = nullptr;
  ImuAlignmentOptions alignment;
  Eigen::Vector3d initialAttitudeSigma = Eigen::Vector3d(0.1, 0.1, 0.5);  // rad, body axes (weak)
  double initialGyroBiasSigma = 0.005;   // rad/s (1000 deg/h: far wider than a calibrated MPU6050)
  double initialAccelBiasSigma = 0.2;    // m/s^2 (20 mg)
  // Re-integrate an interval when the bias estimate has moved this far from its linearisation
  // point (the first-order correction is then no longer good to a small fraction of a sigma).
  double repreintegrateGyroBias = 2e-4;  // rad/s
  double repreintegrateAccelBias = 0.02; // m/s^2
  // A solve stops at a step that changes the cost by at most this (src/graph/settled_callback.h).
  double settledCostChange = 0.005;
  // The estimated atmosphere (graph/atmosphere_model.h; default: none).
  AtmosphereModel atmosphere;
};

class SessionProblem {
 public:
  /// `warmStart` (optional): a solved problem of the same session's epochs whose states and
  /// arc values start this one (the slip stage rebuilds the problem after it splits or merges
  /// arcs): states are copied (and IMU intervals integrated at its biases); an arc that starts
  /// at the same epoch as one of its arcs takes that value, a new arc (split off) the value that
  /// zeroes the median of its carrier residuals.
  SessionProblem(const Session& session, const SessionProblemOptions& options, const SessionProblem* warmStart = nullptr);
  SessionProblem(const SessionProblem&) = delete;
  SessionProblem& operator=(const SessionProblem&) = delete;

  /// Switches the code, carrier and Doppler factors between plain least squares (the first
  /// pass, from SPP initial values metres off) and their robust losses.
  void setRobust(bool robust);
  /// Holds the double difference N_arc - N_refArc at `integer` cycles.
  void holdDoubleDifference(int arc, int refArc, double integer);
  /// Removes the hold of N_arc - N_refArc; returns whether there was one.
  bool releaseDoubleDifference(int arc, int refArc);

  /// `progress` (optional) hears (stage, iteration, maxIterations) after every iteration.
  ceres::Solver::Summary solve(int maxIterations = 200, const io::ProgressFn& progress = {},
                               const std::string& stage = "solve");
  /// The solver options of solve() (SuiteSparse sparse normal Cholesky, tight tolerances).
  static ceres::Solver::Options solverOptions(int maxIterations);
  FactorResidual evaluate(const FactorRecord& factor) const;

  bool hasImu() const { return options_.imu != nullptr; }
  const ImuSession* imuSession() const { return options_.imu; }
  const ImuAlignment& alignment() const { return alignment_; }
  /// Re-integrates the IMU intervals whose bias moved beyond the options' thresholds from the
  /// linearisation point and replaces their factors; returns how many.
  int repreintegrate();
  /// The antenna phase centre (ECEF) of state k: the state itself without IMU.
  Eigen::Vector3d antennaPosition(int k) const;
  Eigen::Vector3d antennaVelocity(int k) const;

  ceres::Problem& problem() { return *problem_; }
  const Session& session() const { return session_; }
  std::vector<NavState>& states() { return states_; }
  const std::vector<NavState>& states() const { return states_; }
  AmbiguityArcs& arcs() { return arcs_; }
  const AmbiguityArcs& arcs() const { return arcs_; }
  const std::vector<FactorRecord>& factors() const { return factors_; }
  double* ambiguity(int arc) { return &arcs_[arc].value; }
  AtmosphereStates& atmosphere() { return atmosphere_; }
  const AtmosphereStates& atmosphere() const { return atmosphere_; }
  bool robust() const { return losses_.robust(); }

 private:
  void initialiseStates(const SessionProblem* warmStart);
  void warmStartArcs(const SessionProblem& from);
  void addEpochFactors(int k, const SessionProblem* warmStart);
  void addMotionFactor(int k);
  void addImuFactors(int k);
  void addInitialStatePriors();
  ceres::CostFunction* imuFactorFor(int k, const ins::ImuBias& bias);
  void addAmbiguityPriors();

  const Session& session_;
  SessionProblemOptions options_;
  std::vector<NavState> states_;
  AmbiguityArcs arcs_;
  AtmosphereStates atmosphere_;
  ceres::EigenQuaternionManifold quaternionManifold_;  // for every attitude block; outlives the problem
  // Loss wrappers outlive the problem (declared before it): the problem does not own them.
  GnssRobustLosses losses_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<FactorRecord> factors_;
  ImuAlignment alignment_;
  std::vector<ins::ImuBias> preintegrationBias_;  // linearisation bias of the IMU factor ending at state k
  std::vector<std::size_t> imuFactorOf_;  // index into factors_ of the IMU factor ending at state k
  std::vector<Eigen::Vector3d> bodyRate_;  // bias-corrected w_ib_b at each epoch (lever-arm velocity)
};

}  // namespace slipguard::graph
