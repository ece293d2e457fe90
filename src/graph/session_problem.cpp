#include "slipguard/graph/session_problem.h"

#include <algorithm>

#include "slipguard/graph/sparse_covariance.h"
#include "slipguard/graph/sparse_gauss_newton.h"

#include <chrono>

#include "factors/antenna_lever_arm.h"
#include "factors/dd_ambiguity_hold_factor.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/core/statistics.h"
#include "settled_callback.h"

#include <iterator>
#include <map>
#include <tuple>

namespace slipguard::graph {

const char* toString(FactorKind kind) {
  switch (kind) {
    case FactorKind::Code: return "code";
    case FactorKind::Carrier: return "carrier";
    case FactorKind::Doppler: return "doppler";
    case FactorKind::Motion: return "motion";
    case FactorKind::Imu: return "imu";
    case FactorKind::BiasWalk: return "bias_walk";
    case FactorKind::AttitudeWalk: return "attitude_walk";
    case FactorKind::StatePrior: return "state_prior";
    case FactorKind::AmbiguityPrior: return "ambiguity_prior";
    case FactorKind::AmbiguityHold: return "hold";
    case FactorKind::Atmosphere: return "atmosphere";
  }
  return "?";
}

SessionProblem::SessionProblem(const Session& session, const SessionProblemOptions& options,
                               const SessionProblem* warmStart)
    : session_(session),
      options_(options),
      arcs_(options.maxGapSeconds),
      atmosphere_(options.atmosphere, session.epochs.size(), options.maxGapSeconds, ecefToGeodetic(session.basePosition).lat),
      losses_(options.codeHuberK, options.carrierCauchyC, options.dopplerHuberK) {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = hasImu();  // re-integrated IMU factors are replaced
  problem_ = std::make_unique<ceres::Problem>(po);
  if (warmStart && warmStart->states_.size() != session.epochs.size())
    throw Error("warm start from a problem of another session (" + std::to_string(warmStart->states_.size()) +
                " states, " + std::to_string(session.epochs.size()) + " epochs)");
  initialiseStates(warmStart);
  if (hasImu()) {
    imuFactorOf_.assign(states_.size(), 0);
    preintegrationBias_.assign(states_.size(), ins::ImuBias::Zero());
  }
  std::size_t factorCount = 2 * states_.size();  // the motion or IMU factors, and room for the priors
  for (const auto& epoch : session.epochs)
    for (const auto& set : epoch.sets) factorCount += set.size();
  factors_.reserve(factorCount);
  for (int k = 0; k < static_cast<int>(states_.size()); ++k) {
    addEpochFactors(k, warmStart);
    if (k > 0) hasImu() ? addImuFactors(k) : addMotionFactor(k);
  }
  if (hasImu()) {
    for (auto& s : states_) problem_->SetManifold(s.attitude, &quaternionManifold_);
    addInitialStatePriors();
  }
  addAmbiguityPriors();
  if (warmStart) warmStartArcs(*warmStart);
}

void SessionProblem::initialiseStates(const SessionProblem* warmStart) {
  const auto& epochs = session_.epochs;
  if (warmStart) {
    states_ = warmStart->states_;
    alignment_ = warmStart->alignment_;
    bodyRate_ = warmStart->bodyRate_;
    return;
  }
  states_.resize(epochs.size());
  for (std::size_t k = 0; k < epochs.size(); ++k) {
    NavState& s = states_[k];
    s.time = epochs[k].time;
    Eigen::Map<Eigen::Vector3d>(s.position) = epochs[k].sppPosition;
    Eigen::Vector3d v = epochs[k].sppVelocity;
    if (!epochs[k].velocityValid && epochs.size() > 1) {
      // No Doppler velocity: the difference of neighbouring SPP positions.
      const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < epochs.size() ? k + 1 : k;
      const double dt = epochs[b].time - epochs[a].time;
      v = dt > 0 ? Eigen::Vector3d((epochs[b].sppPosition - epochs[a].sppPosition) / dt) : Eigen::Vector3d::Zero();
    }
    Eigen::Map<Eigen::Vector3d>(s.velocity) = v;
  }
  if (!hasImu()) return;
  // IMU states: attitude from the alignment, the position moved from the antenna to the IMU.
  alignment_ = alignImu(*options_.imu, session_, options_.alignment);
  bodyRate_.resize(states_.size());
  for (std::size_t k = 0; k < states_.size(); ++k) {
    NavState& s = states_[k];
    const Eigen::Quaterniond& q = alignment_.attitude[k];
    Eigen::Map<Eigen::Vector4d>(s.attitude) = q.coeffs();
    Eigen::Map<Eigen::Matrix<double, 6, 1>>(s.bias) = alignment_.bias;
    Eigen::Map<Eigen::Vector3d>(s.position) -= q * options_.imu->leverArm;
    bodyRate_[k] = options_.imu->nearest(s.time).omega_ib_b - alignment_.bias.head<3>();
  }
}

void SessionProblem::addEpochFactors(int k, const SessionProblem* warmStart) {
  const SessionEpoch& epoch = session_.epochs[static_cast<std::size_t>(k)];
  NavState& state = states_[static_cast<std::size_t>(k)];
  // Arcs first: every carrier single difference of the epoch, the references included.
  ArcOfCarrier arcOf;
  for (const auto& c : epoch.carriers) arcOf[{c.sat, c.code}] = arcs_.observe(c, k, epoch.time);
  GnssStateBlocks blocks;
  blocks.position = state.position;
  blocks.velocity = state.velocity;
  if (hasImu()) {
    blocks.attitude = state.attitude;
    blocks.leverArm = options_.imu->leverArm;
    blocks.bodyRate = bodyRate_[static_cast<std::size_t>(k)];
  }
  AtmosphereBlocks atmosphere;
  if (atmosphere_.any())
    atmosphere = atmosphere_.addEpoch(*problem_, epoch, k, warmStart ? &warmStart->atmosphere_ : nullptr, factors_);
  std::vector<FactorRecord> records = addGnssEpochFactors(*problem_, epoch, k, blocks, losses_.losses(), arcOf,
                                                          [this](int arc) { return ambiguity(arc); },
                                                          atmosphere_.any() ? &atmosphere : nullptr);
  factors_.insert(factors_.end(), std::make_move_iterator(records.begin()), std::make_move_iterator(records.end()));
}

void SessionProblem::addMotionFactor(int k) {
  factors_.push_back(graph::addMotionFactor(*problem_, states_[static_cast<std::size_t>(k - 1)],
                                            states_[static_cast<std::size_t>(k)], k, options_.motionQHorizontal,
                                            options_.motionQVertical));
}

ceres::CostFunction* SessionProblem::imuFactorFor(int k, const ins::ImuBias& bias) {
  const NavState& a = states_[static_cast<std::size_t>(k - 1)];
  const NavState& b = states_[static_cast<std::size_t>(k)];
  return imuFactorCost(preintegrateBetween(*options_.imu, a, b, bias), a, b);
}

void SessionProblem::addImuFactors(int k) {
  NavState& a = states_[static_cast<std::size_t>(k - 1)];
  NavState& b = states_[static_cast<std::size_t>(k)];
  const ins::ImuBias bias = Eigen::Map<const ins::ImuBias>(a.bias);
  imuFactorOf_[static_cast<std::size_t>(k)] = factors_.size();  // the IMU factor, then the bias walk
  for (const auto& r : graph::addImuFactors(*problem_, *options_.imu, preintegrateBetween(*options_.imu, a, b, bias), a, b, k))
    factors_.push_back(r);
  preintegrationBias_[static_cast<std::size_t>(k)] = bias;
}

void SessionProblem::addInitialStatePriors() {
  // Centred on the alignment (not the state, which a warm start has already moved).
  for (const auto& r : graph::addInitialStatePriors(*problem_, states_.front(), 0, alignment_.attitude.front(), alignment_.bias,
                                                    options_.initialAttitudeSigma, options_.initialGyroBiasSigma,
                                                    options_.initialAccelBiasSigma))
    factors_.push_back(r);
}

int SessionProblem::repreintegrate() {
  int count = 0;
  for (int k = 1; k < static_cast<int>(states_.size()) && hasImu(); ++k) {
    const ins::ImuBias now = Eigen::Map<const ins::ImuBias>(states_[static_cast<std::size_t>(k - 1)].bias);
    const ins::ImuBias& lin = preintegrationBias_[static_cast<std::size_t>(k)];
    if ((now.head<3>() - lin.head<3>()).cwiseAbs().maxCoeff() < options_.repreintegrateGyroBias &&
        (now.tail<3>() - lin.tail<3>()).cwiseAbs().maxCoeff() < options_.repreintegrateAccelBias)
      continue;
    FactorRecord& record = factors_[imuFactorOf_[static_cast<std::size_t>(k)]];
    problem_->RemoveResidualBlock(record.block);
    NavState& a = states_[static_cast<std::size_t>(k - 1)];
    NavState& b = states_[static_cast<std::size_t>(k)];
    record.block = problem_->AddResidualBlock(imuFactorFor(k, now), nullptr, a.position, a.attitude, a.velocity, a.bias,
                                              b.position, b.attitude, b.velocity);
    preintegrationBias_[static_cast<std::size_t>(k)] = now;
    ++count;
  }
  return count;
}

Eigen::Vector3d SessionProblem::antennaPosition(int k) const {
  const NavState& s = states_[static_cast<std::size_t>(k)];
  const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(s.position);
  if (!hasImu()) return p;
  return p + Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(s.attitude)) * options_.imu->leverArm;
}

Eigen::Vector3d SessionProblem::antennaVelocity(int k) const {
  const NavState& s = states_[static_cast<std::size_t>(k)];
  Eigen::Vector3d v;
  if (!hasImu()) return Eigen::Map<const Eigen::Vector3d>(s.velocity);
  factors::antennaVelocity(s.velocity, s.attitude, options_.imu->leverArm, bodyRate_[static_cast<std::size_t>(k)], v.data());
  return v;
}

void SessionProblem::addAmbiguityPriors() {
  for (auto& arc : arcs_) {
    arc.value = arc.initialValue();
    factors_.push_back(addAmbiguityPrior(*problem_, arc, options_.ambiguityPriorSigma));
  }
}

void SessionProblem::warmStartArcs(const SessionProblem& from) {
  std::map<std::tuple<gnss::SatId, std::string, int>, double> valueAt;
  for (const auto& arc : from.arcs_) valueAt[{arc.sat, arc.code, arc.firstEpoch}] = arc.value;
  std::map<int, std::vector<double>> shifts;  // new arcs -> the shifts that zero their residuals
  for (auto& arc : arcs_) {
    const auto it = valueAt.find({arc.sat, arc.code, arc.firstEpoch});
    if (it != valueAt.end()) arc.value = it->second;
    else shifts[arc.id];
  }
  // A split-off arc: its phase-minus-code start may be cycles off, while the other arcs and the
  // states are already right: the value that centres its carrier residuals is far closer.
  // (One pass over the factors, evaluated before any value moves.)
  for (const auto& f : factors_) {
    if (f.kind != FactorKind::Carrier) continue;
    const auto a = shifts.find(f.arc), b = shifts.find(f.refArc);
    if (a == shifts.end() && b == shifts.end()) continue;
    const double r = evaluate(f).residual;  // m, predicted - observed
    if (a != shifts.end()) a->second.push_back(-r / arcs_[f.arc].wavelength);
    if (b != shifts.end()) b->second.push_back(r / arcs_[f.refArc].wavelength);
  }
  for (const auto& [id, s] : shifts)
    if (!s.empty()) arcs_[id].value += median(s);
}

void SessionProblem::setRobust(bool robust) { losses_.setRobust(robust); }

void SessionProblem::holdDoubleDifference(int arc, int refArc, double integer) {
  FactorRecord record;
  record.kind = FactorKind::AmbiguityHold;
  record.sat = arcs_[arc].sat;
  record.ref = arcs_[refArc].sat;
  record.signal = arcs_[arc].code;
  record.arc = arc;
  record.refArc = refArc;
  record.epoch = arcs_[arc].firstEpoch;
  record.sigma = options_.holdSigma;
  record.block = problem_->AddResidualBlock(factors::DdAmbiguityHoldFactor::Create(integer, options_.holdSigma), nullptr,
                                            ambiguity(arc), ambiguity(refArc));
  factors_.push_back(record);
}

bool SessionProblem::releaseDoubleDifference(int arc, int refArc) {
  const auto it = std::find_if(factors_.begin(), factors_.end(), [&](const FactorRecord& f) {
    return f.kind == FactorKind::AmbiguityHold && f.arc == arc && f.refArc == refArc;
  });
  if (it == factors_.end()) return false;
  problem_->RemoveResidualBlock(it->block);
  factors_.erase(it);
  return true;
}

namespace {
// Reports each solver iteration to a ProgressFn.
class IterationProgress : public ceres::IterationCallback {
 public:
  IterationProgress(const io::ProgressFn& progress, std::string stage, int maxIterations)
      : progress_(progress), stage_(std::move(stage)), max_(static_cast<std::size_t>(maxIterations)) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    progress_(stage_, static_cast<std::size_t>(summary.iteration), max_);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const io::ProgressFn& progress_;
  std::string stage_;
  std::size_t max_;
};
}  // namespace

ceres::Solver::Options SessionProblem::solverOptions(int maxIterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  o.max_num_iterations = maxIterations;
  // The parameter tolerance is relative to the norm of all parameters (positions ~6e6 m each,
  // SD ambiguities up to ~1e8 cycles, so |x| ~ 1e8-1e9): 1e-14 stops at steps of ~10 um in
  // total, well below a millimetre; Ceres' default 1e-8 would stop at metres.
  o.parameter_tolerance = 1e-14;
  o.function_tolerance = 1e-10;
  o.gradient_tolerance = 1e-14;
  o.num_threads = 1;
  return o;
}

ceres::Solver::Summary SessionProblem::solve(int maxIterations, const io::ProgressFn& progress, const std::string& stage) {
  const auto start = std::chrono::steady_clock::now();
  const GaussNewtonRun gn = sparseGaussNewton(*problem_, timeOrder(*this), options_.settledCostChange, maxIterations);
  if (progress) progress(stage, static_cast<std::size_t>(gn.iterations), static_cast<std::size_t>(maxIterations));
  if (gn.settled) {
    ceres::Solver::Summary summary;
    summary.termination_type = ceres::USER_SUCCESS;
    summary.iterations.resize(static_cast<std::size_t>(gn.iterations));
    summary.initial_cost = gn.initialCost;
    summary.final_cost = gn.finalCost;
    summary.message = "Gauss-Newton on the sparse normal equations settled";
    summary.total_time_in_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
  }
  ceres::Solver::Options o = solverOptions(maxIterations);
  IterationProgress callback(progress, stage, maxIterations);
  if (progress) o.callbacks.push_back(&callback);
  SettledCallback settled(options_.settledCostChange, o.initial_trust_region_radius);
  o.callbacks.push_back(&settled);
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem_.get(), &summary);
  // Levenberg-Marquardt from where Gauss-Newton handed over: both counted.
  summary.total_time_in_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (gn.iterations > 0) {
    summary.initial_cost = gn.initialCost;
    summary.iterations.insert(summary.iterations.begin(), static_cast<std::size_t>(gn.iterations), ceres::IterationSummary());
    summary.message = std::to_string(gn.iterations) + " Gauss-Newton steps, then " + summary.message;
  }
  return summary;
}


FactorResidual SessionProblem::evaluate(const FactorRecord& factor) const {
  return evaluateFactor(*problem_, factor, losses_.activeLossOf(factor.kind));
}

}  // namespace slipguard::graph
