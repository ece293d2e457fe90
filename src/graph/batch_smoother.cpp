#include "slipguard/graph/batch_smoother.h"

#include "slipguard/graph/cost_attribution.h"
#include "slipguard/graph/sparse_covariance.h"

#include "factors/antenna_lever_arm.h"

#include <chrono>
#include <cmath>
#include <map>
#include <set>

namespace slipguard::graph {
namespace {

SolverStage runStage(SessionProblem& problem, const std::string& name, int maxIterations,
                     const io::ProgressFn& progress) {
  const ceres::Solver::Summary s = problem.solve(maxIterations, progress, name);
  SolverStage stage;
  stage.name = name;
  stage.iterations = static_cast<int>(s.iterations.size());
  stage.converged = s.termination_type == ceres::CONVERGENCE || s.termination_type == ceres::USER_SUCCESS;  // settled
  stage.initialCost = s.initial_cost;
  stage.finalCost = s.final_cost;
  stage.seconds = s.total_time_in_seconds;
  stage.message = s.message;
  return stage;
}

// Marginal covariances from the whole batch: every epoch's position, and in IMU sessions its
// attitude (3x3 in the tangent space: a rotation in the ECEF frame, as EigenQuaternionManifold
// perturbs on the left) and biases (6x6), from one sparse factorisation in time order and its
// selected inverse (sparse_covariance.h). Fixed arcs are held constant meanwhile: their DDs are
// held at integers (sigma 1e-3 cycles), so this changes the result negligibly, and it keeps the
// factor banded (a hold joins an arc to its reference arc, which may be far away in time).
bool marginalCovariances(SessionProblem& problem, const std::set<int>& fixedArcs, std::vector<EpochSolution>& epochs) {
  for (const int arc : fixedArcs) problem.problem().SetParameterBlockConstant(problem.ambiguity(arc));
  const SparseCovariance covariance(problem.problem(), timeOrder(problem));
  for (const int arc : fixedArcs) problem.problem().SetParameterBlockVariable(problem.ambiguity(arc));
  if (!covariance.ok()) return false;
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    NavState& s = problem.states()[k];
    if (!problem.hasImu()) {
      epochs[k].positionCovariance = covariance.block(s.position, s.position);
      continue;
    }
    // The antenna's, as its position is written: p + C l, the attitude's share through the arm.
    const Eigen::MatrixXd S = covariance.matrix({s.position, s.attitude});
    const Eigen::Matrix<double, 3, 6> J = factors::antennaPositionTangentJacobian(s.attitude, problem.imuSession()->leverArm);
    epochs[k].positionCovariance = J * S * J.transpose();
    // EigenQuaternionManifold's tangent is half the rotation vector (Plus multiplies by
    // [cos|d|, sin|d| d/|d|], a rotation by 2|d|): the rotation's covariance is four times it.
    epochs[k].attitudeCovariance = 4.0 * S.bottomRightCorner<3, 3>();
    epochs[k].biasCovariance = covariance.block(s.bias, s.bias);
  }
  return true;
}

}  // namespace

EpochCounts countEpochs(const std::vector<EpochSolution>& epochs) {
  EpochCounts c;
  for (const auto& e : epochs)
    (e.quality == 1 ? c.fixed : e.quality == 2 ? c.floating : e.quality == 7 ? c.bridged : c.codeOnly)++;
  return c;
}

SmootherOptions smootherOptions(const io::SolveConfig& config, double interval) {
  SmootherOptions o;
  o.problem.motionQHorizontal = config.motionQHorizontal;
  o.problem.motionQVertical = config.motionQVertical;
  o.problem.maxGapSeconds = config.maxGapSeconds > 0 ? config.maxGapSeconds : 1.5 * interval;
  o.resolution.ratioThreshold = config.ratioThreshold;
  o.resolution.minSuccessRate = config.minSuccessRate;
  o.resolution.minFixed = config.minFixedAmbiguities;
  o.minFixedPerEpoch = config.minFixedPerEpoch;
  o.maxFixedSigma = config.maxFixedSigmaM;
  o.maxIterations = config.maxIterations;
  o.slips.enabled = config.slipRepair;
  o.slips.steps.falseAlarm = config.slipFalseAlarm;
  o.slips.maxRepairGapS = config.maxSlipRepairGapSeconds;
  o.ionosphere = ionosphereMode(config.ionosphere);
  o.troposphere = troposphereMode(config.troposphere);
  return o;
}

SmootherResult runBatchSmoother(Session& session, std::unique_ptr<SessionProblem>& problemPtr,
                                const SmootherOptions& options, const io::ProgressFn& progress) {
  SmootherResult result;
  SessionProblemOptions problemOptions = options.problem;
  problemOptions.atmosphere = result.atmosphere = chooseAtmosphere(options.ionosphere, options.troposphere, session);
  const auto built = std::chrono::steady_clock::now();
  problemPtr = std::make_unique<SessionProblem>(session, problemOptions);
  result.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - built).count();
  problemPtr->setRobust(false);
  result.stages.push_back(runStage(*problemPtr, "float", options.maxIterations, progress));
  // The IMU intervals were integrated with the alignment's bias; once the float solution has
  // estimated the biases, those that moved far are integrated again (and once more after the
  // robust stage, which can move them again).
  result.repreintegrated += problemPtr->repreintegrate();
  problemPtr->setRobust(true);
  result.stages.push_back(runStage(*problemPtr, "float_robust", options.maxIterations, progress));
  if (problemPtr->hasImu()) {
    const int again = problemPtr->repreintegrate();
    result.repreintegrated += again;
    if (again > 0) result.stages.push_back(runStage(*problemPtr, "float_robust_reintegrated", options.maxIterations, progress));
  }
  result.slips = runSlipStage(session, problemPtr, problemOptions, options.slips, [&](SessionProblem& p, const std::string& name) {
    result.stages.push_back(runStage(p, name, options.maxIterations, progress));
  });

  SessionProblem& problem = *problemPtr;
  result.fixing = resolveBatchAmbiguities(problem, options.resolution);
  if (options.afterFixing) options.afterFixing(result.fixing);
  if (result.fixing.fixed) {
    const CarrierCosts floatCosts(problem);
    const double floatCost = totalCost(problem);
    holdFixedAmbiguities(problem, result.fixing);
    result.stages.push_back(runStage(problem, "fixed", options.maxIterations, progress));
    result.holds = checkHolds(problem, result.fixing, floatCosts, floatCost, options.holds, [&](const std::string& name) {
      result.stages.push_back(runStage(problem, name, options.maxIterations, progress));
    });
  }
  for (const auto& stage : result.stages) result.converged = result.converged && stage.converged;

  const auto& states = problem.states();
  result.imu = problem.hasImu();
  result.epochs.resize(states.size());
  std::vector<std::set<gnss::SatId>> satellites(states.size()), fixedSatellites(states.size());
  for (std::size_t k = 0; k < states.size(); ++k) {
    EpochSolution& e = result.epochs[k];
    e.time = states[k].time;
    e.position = problem.antennaPosition(static_cast<int>(k));
    e.velocity = problem.antennaVelocity(static_cast<int>(k));
    e.attitude = Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(states[k].attitude)).normalized();
    e.bias = Eigen::Map<const ins::ImuBias>(states[k].bias);
    e.quality = 4;
  }
  const auto& fixedArcs = result.fixing.fixedArcs;
  std::map<int, double> ratioOfArc;  // fixed DD's arc -> the ratio of the decision that fixed it
  std::set<int> releasedArcs;        // arcs of DDs whose hold the check released
  for (const auto& dd : result.fixing.dds) {
    if (dd.fixed) ratioOfArc[dd.arc] = dd.ratio;
    if (dd.released) releasedArcs.insert(dd.arc);
  }
  std::vector<std::set<gnss::SatId>> integerSatellites(states.size());  // in DDs that may be fixed
  std::vector<bool> touchedByRelease(states.size(), false);
  std::vector<double> epochRatio(states.size(), 0.0);
  for (const auto& f : problem.factors()) {
    if (f.kind != FactorKind::Code && f.kind != FactorKind::Carrier && f.kind != FactorKind::Doppler) continue;
    const FactorResidual r = problem.evaluate(f);
    if (r.weight < 0.5) ++result.outliersDownWeighted;
    EpochSolution& e = result.epochs[static_cast<std::size_t>(f.epoch)];
    satellites[static_cast<std::size_t>(f.epoch)].insert({f.sat, f.ref});
    if (f.kind != FactorKind::Carrier) continue;
    const auto k = static_cast<std::size_t>(f.epoch);
    ++e.carrierDds;
    if (!problem.arcs()[f.arc].floatOnly && !problem.arcs()[f.refArc].floatOnly) integerSatellites[k].insert({f.sat, f.ref});
    if (releasedArcs.count(f.arc) || releasedArcs.count(f.refArc)) touchedByRelease[k] = true;
    if (fixedArcs.count(f.arc) && fixedArcs.count(f.refArc) &&
        result.fixing.refOf[static_cast<std::size_t>(f.arc)] == result.fixing.refOf[static_cast<std::size_t>(f.refArc)] &&
        std::abs(r.normalized) <= options.fixedResidualLimit) {
      ++e.fixedDds;
      fixedSatellites[k].insert({f.sat, f.ref});
      for (const int arc : {f.arc, f.refArc}) {
        const auto it = ratioOfArc.find(arc);
        if (it != ratioOfArc.end()) epochRatio[k] = epochRatio[k] > 0 ? std::min(epochRatio[k], it->second) : it->second;
      }
    }
  }
  const auto start = std::chrono::steady_clock::now();
  result.covarianceComputed = marginalCovariances(problem, result.fixing.fixedArcs, result.epochs);
  result.covarianceSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (std::size_t k = 0; k < states.size(); ++k) {
    EpochSolution& e = result.epochs[k];
    e.satellites = static_cast<int>(satellites[k].size());
    if (e.carrierDds > 0) e.quality = 2;
    if (problem.session().epochs[k].imuOnly) e.quality = 7;
    // Fixed: enough satellites' held DDs agree with the solution (counted in satellites, so two
    // bands of three satellites are not "4 DDs"), and they determine the position (a fix with
    // 5 satellites low in one part of the sky can still be decimetres off).
    const double sigma3d = std::sqrt(e.positionCovariance.trace());
    const int fixedSats = static_cast<int>(fixedSatellites[k].size());
    const bool allHeld = fixedSats >= 2 && fixedSatellites[k] == integerSatellites[k];
    if (result.converged && result.covarianceComputed && (fixedSats > options.minFixedPerEpoch || allHeld) &&
        !touchedByRelease[k] && sigma3d <= options.maxFixedSigma)
      e.quality = 1;
    e.ratio = e.quality == 1 ? epochRatio[k] : 0.0;
  }
  return result;
}

}  // namespace slipguard::graph
