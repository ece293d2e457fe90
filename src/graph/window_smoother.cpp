#include "slipguard/graph/window_smoother.h"

#include "factors/antenna_lever_arm.h"
#include "slipguard/core/earth.h"
#include "slipguard/core/error.h"
#include "slipguard/core/rotations.h"
#include "slipguard/core/statistics.h"
#include "settled_callback.h"
#include "window_smoother_parts.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

namespace slipguard::graph {
namespace {
// Adds the seconds from construction to destruction to `total` (the summary's phase times).
class PhaseTimer {
 public:
  explicit PhaseTimer(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~PhaseTimer() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};
}  // namespace

WindowSmoother::WindowSmoother(const Session& session, const WindowOptions& options)
    : options_(options),
      arcs_(options.smoother.problem.maxGapSeconds),
      losses_(options.smoother.problem.codeHuberK, options.smoother.problem.carrierCauchyC,
              options.smoother.problem.dopplerHuberK) {
  bands_ = session.bands;
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = true;  // states and arcs leave the window every epoch
  problem_ = std::make_unique<ceres::Problem>(po);
}

WindowSmoother::~WindowSmoother() = default;

EpochSolution WindowSmoother::add(const SessionEpoch& epoch) {
  if (!window_.empty() && !(epoch.time - window_.back()->epoch.time > 0.0))
    throw Error("window: epoch " + epoch.time.toString(1) + " is not later than the one before");
  marginalizeLeaving();
  addState(epoch);
  Slot& head = *window_.back();
  if (epoch.imuOnly) {  // no GNSS: the IMU's prediction is the solution
    Linearization lin;
    linearize(lin);
    EpochSolution out = solutionOf(head, false);
    out.quality = 7;
    ++stats_.epochs;
    return out;
  }
  if (window_.size() == 1) {  // no prediction yet: metres off, plain least squares first
    losses_.setRobust(false);
    solve();
  }
  losses_.setRobust(true);
  solve();
  if (options_.slipRepair) detectSlips(head);
  Linearization lin;
  bool haveCovariance = linearize(lin);
  if (haveCovariance) {
    const std::size_t holdsBefore = holds_.size();
    decidePendingSlips(lin);
    const bool repaired = holds_.size() != holdsBefore;
    // (resolveAmbiguities re-solves after the holds it adds; a repair alone needs its own solve)
    if (!(options_.fixAmbiguities && resolveAmbiguities(lin)) && repaired) solve();
    if (holds_.size() != holdsBefore) haveCovariance = linearize(lin);
  }
  if (recheckHolds()) haveCovariance = linearize(lin);
  EpochSolution out = solutionOf(head, haveCovariance);
  ++stats_.epochs;
  return out;
}

void WindowSmoother::marginalizeLeaving() {
  while (window_.size() > 1 &&
         window_.back()->epoch.time - window_.front()->epoch.time > options_.windowSeconds + 1e-6)
    marginalizeOldest();
}

std::vector<EpochSolution> WindowSmoother::takeLagged() {
  std::vector<EpochSolution> out;
  out.swap(lagged_);
  return out;
}

std::vector<EpochSolution> WindowSmoother::finish() {
  marginalizeLeaving();
  std::vector<EpochSolution> out = takeLagged();
  if (window_.empty()) return out;
  // The end of the input: the window solved to convergence (the per-epoch budget no longer applies).
  ceres::Solver::Options o = SessionProblem::solverOptions(options_.smoother.maxIterations);
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem_.get(), &summary);
  lastConverged_ = summary.termination_type == ceres::CONVERGENCE;
  Linearization lin;
  const bool haveCovariance = linearize(lin, true);
  for (std::size_t i = 0; i < window_.size(); ++i)
    out.push_back(solutionOf(*window_[i], haveCovariance));
  return out;
}

void WindowSmoother::addState(const SessionEpoch& epoch) {
  const PhaseTimer timer(stats_.buildSeconds);
  auto owned = std::make_unique<Slot>();
  Slot& slot = *owned;
  slot.index = nextIndex_++;
  slot.epoch = epoch;
  NavState& s = slot.state;
  s.time = epoch.time;
  Eigen::Map<Eigen::Vector3d> p(s.position), v(s.velocity);
  if (!window_.empty()) {
    const NavState& before = window_.back()->state;
    const double dt = epoch.time - before.time;
    v = Eigen::Map<const Eigen::Vector3d>(before.velocity);
    p = Eigen::Map<const Eigen::Vector3d>(before.position) + v * dt;
  }
  // Start (or a prediction far from the epoch's own SPP, after a long gap): from the SPP.
  if (window_.empty() || (epoch.sppValid && (p - epoch.sppPosition).norm() > 50.0)) {
    p = epoch.sppPosition;
    v = epoch.velocityValid ? epoch.sppVelocity : Eigen::Vector3d::Zero();
  }
  problem_->AddParameterBlock(s.position, 3);
  problem_->AddParameterBlock(s.velocity, 3);
  if (hasImu()) addImuState(slot);
  std::vector<int> newArcs;
  addArcs(slot, newArcs);
  for (const auto& f : addGnssEpochFactors(*problem_, slot.epoch, slot.index, gnssBlocks(slot), losses_.losses(),
                                           slot.arcOf, [this](int arc) { return &arcs_[arc].value; }))
    slot.factors.push_back(f);
  if (!window_.empty() && !hasImu())
    slot.factors.push_back(addMotionFactor(*problem_, window_.back()->state, s, slot.index,
                                           options_.smoother.problem.motionQHorizontal,
                                           options_.smoother.problem.motionQVertical));
  window_.push_back(std::move(owned));
  initialiseNewArcs(slot, newArcs);
}

// The IMU part of a new state: attitude and bias blocks; the first state starts at the initial
// attitude and bias with the batch's weak priors, every later one at the IMU's prediction from
// the state before (the preintegration at that state's bias), tied to it by the IMU factor and
// the bias random walk. Positions and velocities are the IMU's, the GNSS factors carry the arm.
void WindowSmoother::addImuState(Slot& slot) {
  const ImuSession& imu = *options_.smoother.problem.imu;
  const SessionProblemOptions& po = options_.smoother.problem;
  NavState& s = slot.state;
  Eigen::Map<Eigen::Vector3d> p(s.position), v(s.velocity);
  Eigen::Map<Eigen::Vector4d> q(s.attitude);
  Eigen::Map<ins::ImuBias> bias(s.bias);
  if (window_.empty()) {
    q = options_.initialAttitude.coeffs();
    bias = options_.initialBias;
    p -= options_.initialAttitude * imu.leverArm;  // the SPP is the antenna's
  } else if (!imu.covers(window_.back()->state.time, s.time)) {  // an IMU gap: the motion model
    NavState& a = window_.back()->state;
    const double dt = s.time - a.time;
    v = Eigen::Map<const Eigen::Vector3d>(a.velocity);
    p = Eigen::Map<const Eigen::Vector3d>(a.position) + v * dt;
    q = Eigen::Map<const Eigen::Vector4d>(a.attitude);
    bias = Eigen::Map<const ins::ImuBias>(a.bias);
    problem_->AddParameterBlock(s.attitude, 4, &quaternionManifold_);
    problem_->AddParameterBlock(s.bias, 6);
    for (const auto& r : addImuGapFactors(*problem_, imu, a, s, slot.index, po.motionQHorizontal, po.motionQVertical,
                                          options_.imuGapAttitudeQ))
      slot.factors.push_back(r);
    ++stats_.imuGapStates;
    return;
  } else {
    NavState& a = window_.back()->state;
    const ins::ImuBias linearisation = Eigen::Map<const ins::ImuBias>(a.bias);
    const auto pre = preintegrateBetween(imu, a, s, linearisation);
    const Eigen::Vector3d pa = Eigen::Map<const Eigen::Vector3d>(a.position);
    const ins::PredictedState predicted =
        pre->predict(pa, Eigen::Map<const Eigen::Vector3d>(a.velocity),
                     Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(a.attitude)), normalGravityEcef(pa), linearisation);
    p = predicted.p;
    v = predicted.v;
    q = predicted.q.normalized().coeffs();
    bias = linearisation;
    problem_->AddParameterBlock(s.attitude, 4, &quaternionManifold_);
    problem_->AddParameterBlock(s.bias, 6);
    for (const auto& r : addImuFactors(*problem_, imu, pre, a, s, slot.index)) slot.factors.push_back(r);
    return;
  }
  problem_->AddParameterBlock(s.attitude, 4, &quaternionManifold_);
  problem_->AddParameterBlock(s.bias, 6);
  for (const auto& r : addInitialStatePriors(*problem_, s, slot.index, options_.initialAttitude, options_.initialBias,
                                             po.initialAttitudeSigma, po.initialGyroBiasSigma, po.initialAccelBiasSigma))
    slot.factors.push_back(r);
}

GnssStateBlocks WindowSmoother::gnssBlocks(Slot& slot) const {
  GnssStateBlocks blocks;
  blocks.position = slot.state.position;
  blocks.velocity = slot.state.velocity;
  if (hasImu()) {
    const ImuSession& imu = *options_.smoother.problem.imu;
    blocks.attitude = slot.state.attitude;
    blocks.leverArm = imu.leverArm;
    blocks.bodyRate = bodyRateOf(slot);
  }
  return blocks;
}

// The bias-corrected body rate at the state's time (the lever arm's velocity).
Eigen::Vector3d WindowSmoother::bodyRateOf(const Slot& slot) const {
  return options_.smoother.problem.imu->nearest(slot.state.time).omega_ib_b -
         Eigen::Map<const ins::ImuBias>(slot.state.bias).head<3>();
}

std::vector<double*> WindowSmoother::windowBlocks() const {
  std::vector<double*> blocks;
  for (const auto& slot : window_) {
    blocks.push_back(slot->state.position);
    blocks.push_back(slot->state.velocity);
    if (hasImu()) {
      blocks.push_back(slot->state.attitude);
      blocks.push_back(slot->state.bias);
    }
  }
  for (const int id : activeArcs_) blocks.push_back(const_cast<double*>(&arcs_[id].value));
  if (static_cast<int>(blocks.size()) != problem_->NumParameterBlocks())
    throw Error("window: " + std::to_string(problem_->NumParameterBlocks()) + " parameter blocks in the problem, " +
                std::to_string(blocks.size()) + " known");
  return blocks;
}

BlockLayout WindowSmoother::layout() const { return BlockLayout(*problem_, windowBlocks()); }

// Gauss-Newton on the window's dense normal equations: each epoch starts within centimetres
// (the prediction, the last solution), where Levenberg-Marquardt with the window's wide trust
// region takes the same steps; a step that raises the cost, or normal equations that are not
// positive definite, hand the epoch to Ceres' Levenberg-Marquardt (solveWithCeres). The solve
// ends with a step that lowers the cost by at most SessionProblemOptions::settledCostChange
// (predicted from the normal equations: 1/2 g^T H^-1 g) and keeps that linearisation for
// linearize(): the covariance of the point before that last step, which is within 0.1 sigma.
void WindowSmoother::solve() {
  const PhaseTimer timer(stats_.solveSeconds);
  ++stats_.solves;
  solved_.reset();
  const BlockLayout blocks = layout();
  const NormalEquationsBuilder builder(*problem_, blocks);
  const double tolerance = options_.smoother.problem.settledCostChange;
  std::vector<double> before;  // the values before the last step
  double costBefore = 0.0;
  for (int iteration = 0; iteration < options_.maxIterations; ++iteration) {
    const NormalEquations ne = builder.build();
    // The cost at the last step's end comes with these equations: a step that raised it more
    // than rounding is not the near-linear case.
    if (!before.empty() && !(ne.cost <= costBefore + tolerance)) {
      restore(*problem_, blocks.blocks, before);
      return solveWithCeres();
    }
    Eigen::LLT<Eigen::MatrixXd> factor(ne.H);
    if (factor.info() != Eigen::Success) return solveWithCeres();
    const Eigen::VectorXd step = -factor.solve(ne.g);
    if (!step.allFinite()) return solveWithCeres();
    const double predicted = -0.5 * ne.g.dot(step);  // 1/2 g^T H^-1 g
    before = valuesOf(*problem_, blocks.blocks);
    costBefore = ne.cost;
    applyStep(*problem_, blocks, step);
    ++stats_.solverIterations;
    if (predicted <= tolerance) {  // settled
      lastConverged_ = true;
      auto lin = std::make_unique<Linearization>();
      lin->layout = blocks;
      lin->factor = std::move(factor);
      solved_ = SolvedLinearization{std::move(lin), fingerprint()};
      return;
    }
  }
  lastConverged_ = false;
  ++stats_.solvesNotConverged;
}

WindowSmoother::ProblemFingerprint WindowSmoother::fingerprint() const {
  ProblemFingerprint f;
  f.layout = windowBlocks();
  f.values = valuesOf(*problem_, f.layout);
  f.residualBlocks = problem_->NumResidualBlocks();
  f.robust = losses_.robust();
  return f;
}

void WindowSmoother::solveWithCeres() {
  ++stats_.ceresSolves;
  solved_.reset();
  ceres::Solver::Options o = SessionProblem::solverOptions(options_.maxIterations);
  if (options_.maxSolverSeconds > 0) o.max_solver_time_in_seconds = options_.maxSolverSeconds;
  o.initial_trust_region_radius = options_.initialTrustRegionRadius;
  o.parameter_tolerance = 1e-12;
  o.function_tolerance = 1e-8;
  o.logging_type = ceres::SILENT;
  SettledCallback settled(options_.smoother.problem.settledCostChange, o.initial_trust_region_radius);
  o.callbacks.push_back(&settled);
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem_.get(), &summary);
  lastConverged_ = summary.termination_type == ceres::CONVERGENCE || settled.settled();
  if (!lastConverged_) ++stats_.solvesNotConverged;
  stats_.solverIterations += summary.iterations.empty() ? 0 : summary.iterations.size() - 1;
}

bool WindowSmoother::linearize(Linearization& lin, bool allPositions) {
  const PhaseTimer timer(stats_.linearizeSeconds);
  // The last solve's linearisation when nothing changed since (in add() it always directly
  // follows a solve); else the normal equations again.
  if (solved_ && solved_->at == fingerprint()) {
    lin = std::move(*solved_->linearization);
    solved_.reset();
  } else {
    solved_.reset();
    lin = Linearization();
    lin.layout = layout();
    lin.factor.compute(normalEquations(*problem_, lin.layout).H);
    if (lin.factor.info() != Eigen::Success) {
      ++stats_.covarianceFailures;
      return false;
    }
  }
  // Position sigmas of the states written next: the head now, those that leave the window after
  // this epoch (all at the end of the input); 3 covariance columns each (6 with the attitude).
  // With the IMU it is the antenna's, p + C l: the attitude's uncertainty (small while the IMU
  // observes it, not across an IMU gap) moves it through the lever arm
  // (factors::antennaPositionTangentJacobian, in the quaternion manifold's tangent).
  auto positionCovarianceOf = [&](Slot& slot) {
    const Eigen::Index o = lin.layout.offset.at(slot.state.position);
    Eigen::Matrix<double, 3, Eigen::Dynamic> J = Eigen::Matrix3d::Identity();
    std::vector<Eigen::Index> at{o, o + 1, o + 2};
    if (hasImu()) {
      J = factors::antennaPositionTangentJacobian(slot.state.attitude, options_.smoother.problem.imu->leverArm);
      const Eigen::Index a = lin.layout.offset.at(slot.state.attitude);
      at.insert(at.end(), {a, a + 1, a + 2});
    }
    Eigen::MatrixXd S(at.size(), at.size());
    for (std::size_t c = 0; c < at.size(); ++c)
      for (std::size_t r = 0; r < at.size(); ++r) S(r, c) = lin.column(at[c])(at[r]);
    slot.positionCovariance = J * S * J.transpose();
    slot.hasCovariance = true;
  };
  const GpsTime& head = window_.back()->epoch.time;
  for (auto& slot : window_)
    if (allPositions || slot == window_.back() || head - slot->epoch.time > options_.windowSeconds + 1e-6)
      positionCovarianceOf(*slot);
  return true;
}

EpochSolution WindowSmoother::solutionOf(const Slot& slot, bool current) const {
  EpochSolution e;
  e.time = slot.epoch.time;
  e.position = Eigen::Map<const Eigen::Vector3d>(slot.state.position);
  e.velocity = Eigen::Map<const Eigen::Vector3d>(slot.state.velocity);
  if (hasImu()) {  // the IMU state's antenna (positionCovariance is the antenna's too)
    const ImuSession& imu = *options_.smoother.problem.imu;
    e.attitude = Eigen::Quaterniond(Eigen::Map<const Eigen::Vector4d>(slot.state.attitude));
    e.bias = Eigen::Map<const ins::ImuBias>(slot.state.bias);
    e.position += e.attitude * imu.leverArm;
    factors::antennaVelocity(slot.state.velocity, slot.state.attitude, imu.leverArm, bodyRateOf(slot), e.velocity.data());
  }
  e.positionCovariance = slot.positionCovariance;
  std::set<gnss::SatId> satellites, fixedSatellites;
  bool disagree = false;
  for (const auto& f : slot.factors) {
    if (f.kind != FactorKind::Code && f.kind != FactorKind::Carrier && f.kind != FactorKind::Doppler) continue;
    satellites.insert(f.sat);
    satellites.insert(f.ref);
    if (f.kind != FactorKind::Carrier) continue;
    ++e.carrierDds;
    if (classOf(f.arc) != classOf(f.refArc)) continue;
    ++e.fixedDds;
    fixedSatellites.insert(f.sat);
    fixedSatellites.insert(f.ref);
    if (std::abs(evaluate(f).normalized) > options_.smoother.fixedResidualLimit) disagree = true;
  }
  e.satellites = static_cast<int>(satellites.size());
  const double sigma3d = std::sqrt(std::max(0.0, e.positionCovariance.trace()));
  const bool fixed = slot.hasCovariance && current && lastConverged_ && !disagree &&
                     static_cast<int>(fixedSatellites.size()) > options_.smoother.minFixedPerEpoch &&
                     sigma3d <= options_.smoother.maxFixedSigma;
  e.quality = fixed ? 1 : e.carrierDds > 0 ? 2 : 4;
  e.ratio = fixed ? lastRatio_ : 0.0;
  return e;
}

void WindowSmoother::marginalizeOldest() {
  const PhaseTimer timer(stats_.marginalizeSeconds);
  Slot& front = *window_.front();
  lagged_.push_back(solutionOf(front, true));
  for (const auto& f : front.factors)
    if ((f.kind == FactorKind::Code || f.kind == FactorKind::Carrier || f.kind == FactorKind::Doppler) &&
        evaluate(f).weight < 0.5)
      ++stats_.outliersDownWeighted;
  std::vector<double*> blocks{front.state.position, front.state.velocity};
  if (hasImu()) {
    blocks.push_back(front.state.attitude);
    blocks.push_back(front.state.bias);
  }
  // An ended arc whose break a pending decision still waits on stays, for pendingArcKeepSeconds
  // after the break: across a tunnel the new arcs are fixed only a few epochs after it, when the
  // last state before it is leaving (its information then goes into the prior with the state).
  std::set<int> awaited;
  const GpsTime& head = window_.back()->epoch.time;
  for (const auto& p : pending_)
    if (head - slips_[p.slip].decision.time <= options_.pendingArcKeepSeconds) awaited.insert(p.previous);
  std::vector<int> arcsOut;
  for (const int id : activeArcs_)
    if (arcs_[id].lastEpoch <= front.index && !awaited.count(id)) {
      blocks.push_back(&arcs_[id].value);
      arcsOut.push_back(id);
    }
  const auto residuals = residualBlocksTouching(*problem_, blocks);
  const MarginalizationPrior prior = marginalize(*problem_, blocks, residuals);
  // Residual blocks first, in the problem's order: RemoveParameterBlock would remove them in the
  // order of a hash set (addresses), reordering the program's residuals from run to run.
  for (const auto id : residuals) problem_->RemoveResidualBlock(id);
  for (double* b : blocks) problem_->RemoveParameterBlock(b);
  addPrior(*problem_, prior);
  stats_.maxPriorRows = std::max(stats_.maxPriorRows, static_cast<int>(prior.J0.rows()));
  const std::set<int> gone(arcsOut.begin(), arcsOut.end());
  for (const int id : arcsOut) activeArcs_.erase(id);
  holds_.erase(std::remove_if(holds_.begin(), holds_.end(),
                              [&](const Hold& h) { return gone.count(h.arc) || gone.count(h.refArc); }),
               holds_.end());
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&](const PendingSlip& p) { return gone.count(p.arc) || gone.count(p.previous); }),
                 pending_.end());
  window_.pop_front();
  ++stats_.marginalized;
}

int WindowSmoother::classOf(int arc) const {
  int a = arc;
  while (fixedClass_[static_cast<std::size_t>(a)] != a) a = fixedClass_[static_cast<std::size_t>(a)];
  return a;
}

long long WindowSmoother::heldDifferenceToClass(int arc) const {
  long long sum = 0;
  for (int a = arc; fixedClass_[static_cast<std::size_t>(a)] != a; a = fixedClass_[static_cast<std::size_t>(a)])
    sum += offsetToParent_[static_cast<std::size_t>(a)];
  return sum;
}

void WindowSmoother::join(int a, int b, long long integer) {
  joins_.push_back(Join{a, b, integer});
  const int ra = classOf(a), rb = classOf(b);
  if (ra == rb) return;
  // N(ra) - N(rb) from N(a) - N(b) and each arc's difference to its root.
  const long long rootDifference = integer - heldDifferenceToClass(a) + heldDifferenceToClass(b);
  if (ra > rb) {
    fixedClass_[static_cast<std::size_t>(ra)] = rb;
    offsetToParent_[static_cast<std::size_t>(ra)] = rootDifference;
  } else {
    fixedClass_[static_cast<std::size_t>(rb)] = ra;
    offsetToParent_[static_cast<std::size_t>(rb)] = -rootDifference;
  }
}

void WindowSmoother::rebuildClasses() {
  std::iota(fixedClass_.begin(), fixedClass_.end(), 0);
  std::fill(offsetToParent_.begin(), offsetToParent_.end(), 0);
  std::vector<Join> joins;
  joins.swap(joins_);
  for (const Join& j : joins)
    if (j.released) joins_.push_back(j);
    else join(j.a, j.b, j.integer);
}

bool WindowSmoother::recheckHolds() {
  if (holds_.empty()) return false;
  // Each held arc's carrier factors against its own class, over the window: one evaluation each.
  std::map<int, std::pair<double, int>> byArc;  // held arc -> (sum of u^2, count)
  for (const auto& hold : holds_) byArc.emplace(hold.arc, std::make_pair(0.0, 0));
  for (const auto& slot : window_)
    for (const auto& f : slot->factors) {
      if (f.kind != FactorKind::Carrier || classOf(f.arc) != classOf(f.refArc)) continue;
      const auto a = byArc.find(f.arc), b = byArc.find(f.refArc);
      if (a == byArc.end() && b == byArc.end()) continue;
      // Twice the carrier's Cauchy cost (u^2 where it is small): a few outliers the loss already
      // down-weights do not fail a correct hold, a wrong cycle (u of tens) on every epoch does.
      const double u = evaluate(f).normalized, c = options_.smoother.problem.carrierCauchyC;
      const double r = c * c * std::log1p(u * u / (c * c));
      for (const auto& it : {a, b})
        if (it != byArc.end()) it->second.first += r, ++it->second.second;
    }
  // Of the holds that fail, the one whose factors rose most per factor is released (a wrong one
  // also raises the DDs of its reference satellite's arc, so the others wait for the next epoch's
  // check, made without it).
  std::vector<std::size_t> failing;
  double worst = 0;
  for (std::size_t h = 0; h < holds_.size(); ++h) {
    const auto& [sum, n] = byArc.at(holds_[h].arc);
    if (n == 0 || sum <= chiSquareUpperQuantile(n, options_.holdRecheckFalseAlarm)) continue;
    const double mean = sum / n;
    if (failing.empty() || mean > worst) failing.assign(1, h), worst = mean;
  }
  if (failing.empty()) return false;
  for (auto it = failing.rbegin(); it != failing.rend(); ++it) {
    const Hold& hold = holds_[*it];
    problem_->RemoveResidualBlock(hold.block);
    released_.insert({hold.arc, hold.refArc, std::llround(hold.integer)});
    for (auto j = joins_.rbegin(); j != joins_.rend(); ++j)
      if (!j->released && j->a == hold.arc && j->b == hold.refArc) {
        j->released = true;
        break;
      }
    if (hold.slip) {  // a repair taken back: the new arc stands on its own
      SlipDecisionRecord& d = slips_[*hold.slip].decision;
      d.status = "new_arc";
      d.repairedCycles.reset();
      d.note = "released";
    }
    holds_.erase(holds_.begin() + static_cast<std::ptrdiff_t>(*it));
    ++stats_.holdsReleased;
  }
  rebuildClasses();
  solve();
  return true;
}

FactorResidual WindowSmoother::evaluate(const FactorRecord& record) const {
  return evaluateFactor(*problem_, record, losses_.activeLossOf(record.kind));
}

std::optional<GpsTime> WindowSmoother::oldestStateTime() const {
  if (window_.empty()) return std::nullopt;
  return window_.front()->state.time;
}

}  // namespace slipguard::graph
