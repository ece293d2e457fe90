#include "slipguard/graph/window_smoother.h"

#include "factors/antenna_lever_arm.h"
#include "factors/dd_ambiguity_hold_factor.h"
#include "factors/prior_factor.h"
#include "slipguard/core/earth.h"
#include "slipguard/graph/ambiguity_fixing.h"
#include "slipguard/core/error.h"
#include "slipguard/core/statistics.h"

#include <Eigen/Cholesky>
#include <Eigen/SparseCore>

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

// A state in the window with its epoch's observations and factors.
struct WindowSmoother::Slot {
  int index = 0;  // epoch counter since the start
  SessionEpoch epoch;
  NavState state;
  ArcOfCarrier arcOf;
  std::vector<FactorRecord> factors;  // GNSS factors of the epoch and the motion factor to the state before
  Eigen::Matrix3d positionCovariance = Eigen::Matrix3d::Zero();
  bool hasCovariance = false;  // from the last linearisation that succeeded
};

// The window linearised at its solution: the Cholesky factor of H = J^T J over every parameter
// block, and the columns of H^-1 (the joint covariance) computed as they are asked for: an epoch
// needs those of the positions and, while something is to be fixed or repaired, of a few arcs,
// O(n^2) each instead of O(n^3) for the whole inverse.
struct WindowSmoother::Linearization {
  std::vector<double*> blocks;
  std::map<const double*, Eigen::Index> offset;  // tangent offset of each block
  Eigen::LLT<Eigen::MatrixXd> factor;
  mutable std::map<Eigen::Index, Eigen::VectorXd> columns;
  const Eigen::VectorXd& column(Eigen::Index i) const {
    auto it = columns.find(i);
    if (it == columns.end()) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(factor.rows());
      e(i) = 1.0;
      it = columns.emplace(i, factor.solve(e)).first;
    }
    return it->second;
  }
  double covariance(const double* a, const double* b) const { return column(offset.at(b))(offset.at(a)); }
  double variance(const double* a) const { return covariance(a, a); }
};

WindowSmoother::WindowSmoother(const Session& session, const WindowOptions& options)
    : options_(options),
      arcs_(options.smoother.problem.maxGapSeconds),
      losses_(options.smoother.problem.codeHuberK, options.smoother.problem.carrierCauchyC,
              options.smoother.problem.dopplerHuberK) {
  session_.basePosition = session.basePosition;
  session_.bands = session.bands;
  session_.interval = session.interval;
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
  addState(epoch);
  Slot& head = *window_.back();
  if (epoch.imuOnly) {  // no GNSS: the IMU's prediction is the solution
    Linearization lin;
    linearize(lin);
    EpochSolution out = solutionOf(head, false);
    out.quality = 7;
    while (window_.size() > 1 && head.epoch.time - window_.front()->epoch.time > options_.windowSeconds + 1e-6)
      marginalizeOldest();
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
  EpochSolution out = solutionOf(head, haveCovariance);
  while (window_.size() > 1 && head.epoch.time - window_.front()->epoch.time > options_.windowSeconds + 1e-6)
    marginalizeOldest();
  ++stats_.epochs;
  return out;
}

std::vector<EpochSolution> WindowSmoother::takeLagged() {
  std::vector<EpochSolution> out;
  out.swap(lagged_);
  return out;
}

std::vector<EpochSolution> WindowSmoother::finish() {
  std::vector<EpochSolution> out = takeLagged();
  if (window_.empty()) return out;
  // The end of the input: the window solved to convergence (the per-epoch budget no longer applies).
  ceres::Solver::Options o = SessionProblem::solverOptions(options_.smoother.maxIterations);
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem_.get(), &summary);
  lastConverged_ = summary.termination_type == ceres::CONVERGENCE;
  Linearization lin;
  const bool haveCovariance = linearize(lin);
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

void WindowSmoother::addArcs(Slot& slot, std::vector<int>& newArcs) {
  for (const auto& c : slot.epoch.carriers) {
    const std::size_t before = arcs_.size();
    const int id = arcs_.observe(c, slot.index, slot.epoch.time);
    slot.arcOf[{c.sat, c.code}] = id;
    if (arcs_.size() > before) newArcs.push_back(id);
    arcSpan_.resize(arcs_.size(), {slot.epoch.time, slot.epoch.time});
    arcSpan_[static_cast<std::size_t>(id)].second = slot.epoch.time;
  }
  for (const int id : newArcs) {
    AmbiguityArc& arc = arcs_[id];
    arc.value = arc.initialValue();
    arcInProblem_.resize(arcs_.size(), false);
    std::optional<SlipDecisionRecord> slip;
    if (arc.previous >= 0 && arcInProblem_[static_cast<std::size_t>(arc.previous)]) {
      slip.emplace();
      slip->time = slot.epoch.time;
      const AmbiguityArc& before = arcs_[arc.previous];
      const auto last = std::find_if(window_.begin(), window_.end(), [&](const auto& s) { return s->index == before.lastEpoch; });
      const double outage = last == window_.end() ? 0.0 : slot.epoch.time - (*last)->epoch.time;
      switch (arc.start) {
        case ArcStart::LossOfLock: slip->detector = "lli", slip->statistic = slip->threshold = 1; break;
        case ArcStart::PreScreen:
          slip->detector = arc.preScreen->detector;
          slip->statistic = arc.preScreen->statistic;
          slip->threshold = arc.preScreen->threshold;
          break;
        default: slip->detector = "gap", slip->statistic = outage, slip->threshold = options_.smoother.problem.maxGapSeconds;
      }
    }
    addArcBlock(id, slip);
  }
}

// The parameter block of a new arc, its weak prior (the batch problem's: it pins each system's
// common shift) and, where it breaks an arc still in the window, a pending repair.
void WindowSmoother::addArcBlock(int id, std::optional<SlipDecisionRecord> slip) {
  arcInProblem_.resize(arcs_.size(), false);
  const std::size_t known = fixedClass_.size();
  fixedClass_.resize(arcs_.size());
  std::iota(fixedClass_.begin() + static_cast<std::ptrdiff_t>(known), fixedClass_.end(), static_cast<int>(known));
  AmbiguityArc& arc = arcs_[id];
  problem_->AddParameterBlock(&arc.value, 1);
  arcInProblem_[static_cast<std::size_t>(id)] = true;
  ++stats_.arcs;
  Eigen::VectorXd mean(1);
  mean << arc.value;
  Eigen::MatrixXd sqrtInformation(1, 1);
  sqrtInformation << 1.0 / options_.smoother.problem.ambiguityPriorSigma;
  problem_->AddResidualBlock(new factors::PriorFactor(mean, sqrtInformation), nullptr, &arc.value);
  if (!slip || !options_.slipRepair || arc.floatOnly) return;
  slip->sat = arc.sat;
  slip->signal = arc.code;
  slip->status = "new_arc";
  WindowSlip record;
  record.decision = *slip;
  record.epochIndex = arc.firstEpoch;
  slips_.push_back(record);
  pending_.push_back(PendingSlip{id, arc.previous, slips_.size() - 1});
}

// A new arc whose DD partner is an arc already solved takes the value that zeroes its carrier
// residuals at the predicted state (the median over its DDs): far closer than phase - code.
void WindowSmoother::initialiseNewArcs(const Slot& slot, const std::vector<int>& newArcs) {
  if (newArcs.empty()) return;
  const std::set<int> fresh(newArcs.begin(), newArcs.end());
  std::map<int, std::vector<double>> shifts;
  for (const auto& f : slot.factors) {
    if (f.kind != FactorKind::Carrier) continue;
    const bool a = fresh.count(f.arc) > 0, b = fresh.count(f.refArc) > 0;
    if (a == b) continue;  // both new (nothing to measure against) or both old
    const double r = evaluate(f).residual;  // m, predicted - observed
    if (a) shifts[f.arc].push_back(-r / arcs_[f.arc].wavelength);
    else shifts[f.refArc].push_back(r / arcs_[f.refArc].wavelength);
  }
  for (const auto& [id, s] : shifts) arcs_[id].value += median(s);
}

void WindowSmoother::solve() {
  const PhaseTimer timer(stats_.solveSeconds);
  ceres::Solver::Options o = SessionProblem::solverOptions(options_.maxIterations);
  // (Sparse normal Cholesky: dense normal equations of the ~6000 x 130 window Jacobian cost
  // twice as much, measured.)

  if (options_.maxSolverSeconds > 0) o.max_solver_time_in_seconds = options_.maxSolverSeconds;
  o.initial_trust_region_radius = options_.initialTrustRegionRadius;
  // Each epoch starts from the last solution and a prediction: a step below 0.1 mm in the
  // parameters (|x| ~ 1e8 with the SD ambiguities in cycles) or a relative cost change below 1e-8
  // is converged for a per-epoch answer; the batch's 1e-14 would spend most iterations there.
  o.parameter_tolerance = 1e-12;
  o.function_tolerance = 1e-8;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem_.get(), &summary);
  // The iteration budget ends a solve whose last step lowered the cost (1/2 chi^2) by at most
  // 0.005: a step of at most 0.1 sigma along its direction. Settled for this epoch (the next one
  // goes on from it), not a failure to converge.
  const bool settled = summary.termination_type == ceres::NO_CONVERGENCE && !summary.iterations.empty() &&
                       std::abs(summary.iterations.back().cost_change) <= 0.005;
  lastConverged_ = summary.termination_type == ceres::CONVERGENCE || settled;
  if (!lastConverged_) ++stats_.solvesNotConverged;
  ++stats_.solves;
  stats_.solverIterations += summary.iterations.empty() ? 0 : summary.iterations.size() - 1;
}

// Carriers of the head epoch beyond the threshold: a slip the pre-screens did not flag. Where
// most DDs of a signal are beyond it, their common reference slipped. Each slipped carrier
// starts a new arc at the head (the old arc ends one epoch before) and the head's carrier
// factors of that signal are rebuilt on the new arcs.
void WindowSmoother::detectSlips(Slot& head) {
  std::map<std::string, std::vector<std::pair<const FactorRecord*, double>>> bySignal;
  for (const auto& f : head.factors)
    if (f.kind == FactorKind::Carrier) bySignal[f.signal].push_back({&f, evaluate(f).normalized});
  std::set<std::pair<gnss::SatId, std::string>> slipped;
  std::map<std::pair<gnss::SatId, std::string>, double> statistic;
  for (const auto& [signal, dds] : bySignal) {
    std::vector<std::pair<const FactorRecord*, double>> beyond;
    for (const auto& d : dds)
      if (std::abs(d.second) > options_.slipThresholdSigma) beyond.push_back(d);
    if (beyond.empty()) continue;
    if (dds.size() >= 3 && 2 * beyond.size() > dds.size()) {
      const auto key = std::make_pair(beyond.front().first->ref, signal);
      slipped.insert(key);
      statistic[key] = median([&] {
        std::vector<double> v;
        for (const auto& d : beyond) v.push_back(std::abs(d.second));
        return v;
      }());
    } else {
      for (const auto& d : beyond) {
        const auto key = std::make_pair(d.first->sat, signal);
        slipped.insert(key);
        statistic[key] = d.second;
      }
    }
  }
  if (slipped.empty()) return;
  std::vector<int> newArcs;
  std::set<std::string> signals;
  for (auto& c : head.epoch.carriers) {
    const auto key = std::make_pair(c.sat, c.code);
    if (!slipped.count(key)) continue;
    const int old = head.arcOf.at(key);
    AmbiguityArc& oldArc = arcs_[old];
    if (oldArc.firstEpoch == head.index) continue;  // started here: nothing to break
    oldArc.lastEpoch = head.index - 1;  // this epoch is no longer the old arc's
    --oldArc.epochs;
    c.link = ArcLink::Break;
    const std::size_t before = arcs_.size();
    const int id = arcs_.observe(c, head.index, head.epoch.time);
    if (arcs_.size() == before) continue;
    head.arcOf[key] = id;
    newArcs.push_back(id);
    arcSpan_.resize(arcs_.size(), {head.epoch.time, head.epoch.time});
    if (window_.size() > 1) arcSpan_[static_cast<std::size_t>(old)].second = window_[window_.size() - 2]->epoch.time;
    signals.insert(c.code);
    arcs_[id].value = arcs_[old].value;  // until initialiseNewArcs measures it
    SlipDecisionRecord slip;
    slip.time = head.epoch.time;
    slip.detector = "window_residual";
    slip.statistic = statistic[key];
    slip.threshold = options_.slipThresholdSigma;
    addArcBlock(id, slip);
  }
  if (newArcs.empty()) return;
  // Rebuild the head's carrier factors of the affected signals on the new arcs.
  std::vector<FactorRecord> kept;
  for (const auto& f : head.factors) {
    if (f.kind == FactorKind::Carrier && signals.count(f.signal)) problem_->RemoveResidualBlock(f.block);
    else kept.push_back(f);
  }
  SessionEpoch affected;
  affected.time = head.epoch.time;
  affected.geometry = head.epoch.geometry;
  for (const auto& set : head.epoch.sets)
    if (set.observable == gnss::DdObservable::Carrier && signals.count(set.code)) affected.sets.push_back(set);
  for (auto& f : addGnssEpochFactors(*problem_, affected, head.index, gnssBlocks(head), losses_.losses(), head.arcOf,
                                     [this](int arc) { return &arcs_[arc].value; }))
    kept.push_back(f);
  head.factors = std::move(kept);
  initialiseNewArcs(head, newArcs);
  solve();
}

bool WindowSmoother::linearize(Linearization& lin) {
  const PhaseTimer timer(stats_.linearizeSeconds);
  lin = Linearization();
  for (const auto& slot : window_) {
    lin.blocks.push_back(slot->state.position);
    lin.blocks.push_back(slot->state.velocity);
    if (hasImu()) {
      lin.blocks.push_back(slot->state.attitude);
      lin.blocks.push_back(slot->state.bias);
    }
  }
  for (std::size_t id = 0; id < arcInProblem_.size(); ++id)
    if (arcInProblem_[id]) lin.blocks.push_back(&arcs_[static_cast<int>(id)].value);
  if (static_cast<int>(lin.blocks.size()) != problem_->NumParameterBlocks())
    throw Error("window: " + std::to_string(problem_->NumParameterBlocks()) + " parameter blocks in the problem, " +
                std::to_string(lin.blocks.size()) + " known");
  Eigen::Index at = 0;
  for (double* b : lin.blocks) {
    lin.offset[b] = at;
    at += problem_->ParameterBlockTangentSize(b);
  }
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = lin.blocks;
  eo.apply_loss_function = true;
  ceres::CRSMatrix J;
  problem_->Evaluate(eo, nullptr, nullptr, nullptr, &J);
  const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor, int>> Js(
      J.num_rows, J.num_cols, static_cast<Eigen::Index>(J.values.size()), J.rows.data(), J.cols.data(),
      J.values.data());
  const Eigen::SparseMatrix<double> Hs = Js.transpose() * Js;
  lin.factor.compute(Eigen::MatrixXd(Hs));
  if (lin.factor.info() != Eigen::Success) {
    ++stats_.covarianceFailures;
    return false;
  }
  for (auto& slot : window_) {
    const Eigen::Index o = lin.offset.at(slot->state.position);
    for (int c = 0; c < 3; ++c) slot->positionCovariance.col(c) = lin.column(o + c).segment<3>(o);
    slot->hasCovariance = true;
  }
  return true;
}

// A new arc of a carrier whose earlier arc is still in the window: where the jump between them is
// determined to a fraction of a cycle and close to an integer, the slip is repaired (the two arcs
// are held at that difference); an arc whose earlier one leaves the window undecided stays new.
void WindowSmoother::decidePendingSlips(const Linearization& lin) {
  const int headIndex = window_.back()->index;
  auto jumpOf = [&](const PendingSlip& p) { return arcs_[p.arc].value - arcs_[p.previous].value; };
  // Covariance of two jumps (new - old arcs).
  auto jumpCovariance = [&](const PendingSlip& p, const PendingSlip& q) {
    const double *a = &arcs_[p.arc].value, *b = &arcs_[p.previous].value;
    const double *c = &arcs_[q.arc].value, *d = &arcs_[q.previous].value;
    return lin.covariance(a, c) - lin.covariance(a, d) - lin.covariance(b, c) + lin.covariance(b, d);
  };
  auto record = [&](const PendingSlip& p, double jump, double sigma, std::optional<double> integer, const char* note) {
    WindowSlip& slip = slips_[p.slip];
    slip.decision.floatJumpCycles = jump;
    slip.decision.jumpSigmaCycles = sigma;
    slip.decision.note = note;
    if (!integer) return;
    addHold(p.arc, p.previous, *integer);
    join(p.arc, p.previous);
    slip.decision.repairedCycles = static_cast<long long>(*integer);
    slip.decision.status = *integer == 0.0 ? "rejected" : "repaired";  // 0: no slip, the arc goes on
    slip.repairLatencyEpochs = headIndex - slip.epochIndex;
  };
  std::vector<PendingSlip> open;
  for (const auto& p : pending_) {
    if (!arcInProblem_[static_cast<std::size_t>(p.arc)] || !arcInProblem_[static_cast<std::size_t>(p.previous)]) continue;
    const double jump = jumpOf(p);
    const double sigma = std::sqrt(std::max(0.0, jumpCovariance(p, p)));
    if (sigma > options_.slipRepairMaxSigma) {
      open.push_back(p);
      continue;
    }
    const double integer = std::round(jump);
    const bool repaired = std::abs(jump - integer) <= std::min(0.25, std::max(3.0 * sigma, 0.05));
    record(p, jump, sigma, repaired ? std::optional<double>(integer) : std::nullopt, "");
  }
  // Every arc of a signal broken at once (a whole-sky outage): their jumps share the common shift
  // of the SD ambiguities, which no double difference sees, so none is determined alone. Their
  // differences to a pivot are: resolved jointly (LAMBDA, ratio and success rate), the pivot's own
  // jump rounded (any integer is as right in DD; note common_shift, as the batch's arc_jumps.h).
  std::map<std::string, std::vector<std::size_t>> byGroup;
  for (std::size_t i = 0; i < open.size(); ++i) byGroup[arcs_[open[i].arc].group()].push_back(i);
  std::set<std::size_t> decided;
  for (const auto& [group, members] : byGroup) {
    if (members.size() < 2) continue;
    const PendingSlip& pivot = open[members.front()];
    const Eigen::Index m = static_cast<Eigen::Index>(members.size()) - 1;
    Eigen::VectorXd d(m);
    Eigen::MatrixXd Q(m, m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const PendingSlip& pi = open[members[static_cast<std::size_t>(i) + 1]];
      d(i) = jumpOf(pi) - jumpOf(pivot);
      for (Eigen::Index j = 0; j < m; ++j) {
        const PendingSlip& pj = open[members[static_cast<std::size_t>(j) + 1]];
        Q(i, j) = jumpCovariance(pi, pj) - jumpCovariance(pi, pivot) - jumpCovariance(pivot, pj) +
                  jumpCovariance(pivot, pivot);
      }
    }
    if (Q.diagonal().maxCoeff() > options_.slipJointMaxSigma * options_.slipJointMaxSigma) continue;
    gnss::AmbiguityResolution r;
    try {
      r = gnss::resolveAmbiguities(d, Q, options_.slipValidation);
    } catch (const Error&) {
      continue;
    }
    if (!r.fixed) continue;
    const double pivotJump = jumpOf(pivot), pivotInteger = std::round(pivotJump);
    record(pivot, pivotJump, std::sqrt(std::max(0.0, jumpCovariance(pivot, pivot))), pivotInteger, "common_shift");
    decided.insert(members.front());
    for (std::size_t j = 0; j < r.fixedIndices.size(); ++j) {
      const std::size_t at = members[static_cast<std::size_t>(r.fixedIndices[j]) + 1];
      const PendingSlip& p = open[at];
      record(p, jumpOf(p), std::sqrt(std::max(0.0, Q(r.fixedIndices[j], r.fixedIndices[j]))),
             pivotInteger + r.integers(static_cast<Eigen::Index>(j)), "common_shift");
      decided.insert(at);
    }
  }
  pending_.clear();
  for (std::size_t i = 0; i < open.size(); ++i)
    if (!decided.count(i)) pending_.push_back(open[i]);
}

// Fix-and-hold over the arcs the head observes: per signal group, the class of arcs already held
// together with the most members is the reference; one arc of every other class (a class is held
// internally, so one DD ties all of it) is differenced against it and resolved.
bool WindowSmoother::resolveAmbiguities(const Linearization& lin) {
  const Slot& head = *window_.back();
  std::map<std::string, std::set<int>> byGroup;
  for (const auto& [key, arc] : head.arcOf)
    if (arcInProblem_[static_cast<std::size_t>(arc)] && !arcs_[arc].floatOnly) byGroup[arcs_[arc].group()].insert(arc);
  std::vector<DdAmbiguity> dds;
  bool anyHeld = false;
  auto longest = [&](const std::vector<int>& members) {
    return *std::max_element(members.begin(), members.end(),
                             [&](int x, int y) { return arcs_[x].epochs < arcs_[y].epochs; });
  };
  for (const auto& [group, members] : byGroup) {
    std::map<int, std::vector<int>> classes;
    for (const int arc : members) classes[classOf(arc)].push_back(arc);
    if (classes.size() < 2) continue;
    const std::vector<int>* refClass = nullptr;
    for (const auto& [root, c] : classes)
      if (!refClass || c.size() > refClass->size() ||
          (c.size() == refClass->size() && arcs_[longest(c)].epochs > arcs_[longest(*refClass)].epochs))
        refClass = &c;
    anyHeld = anyHeld || refClass->size() > 1;
    const int ref = longest(*refClass);
    for (const auto& [root, c] : classes)
      if (&c != refClass) dds.push_back(DdAmbiguity{longest(c), ref, 0, 0, std::nullopt});
  }
  if (dds.empty()) return false;
  const Eigen::Index m = static_cast<Eigen::Index>(dds.size());
  Eigen::VectorXd a(m);
  Eigen::MatrixXd Q(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double* ai = &arcs_[dds[static_cast<std::size_t>(i)].arc].value;
    const double* ri = &arcs_[dds[static_cast<std::size_t>(i)].refArc].value;
    a(i) = *ai - *ri;
    for (Eigen::Index j = 0; j < m; ++j) {
      const double* aj = &arcs_[dds[static_cast<std::size_t>(j)].arc].value;
      const double* rj = &arcs_[dds[static_cast<std::size_t>(j)].refArc].value;
      Q(i, j) = lin.covariance(ai, aj) - lin.covariance(ai, rj) - lin.covariance(ri, aj) + lin.covariance(ri, rj);
    }
  }
  gnss::AmbiguityResolutionOptions resolution = options_.smoother.resolution;
  if (anyHeld) resolution.minFixed = 1;  // adding a satellite to a held set: one DD may validate alone
  ++stats_.fixingAttempts;
  gnss::WideLaneFirstResolution r;
  try {
    r = gnss::resolveWideLaneFirst(a, Q, wideLanePairs(dds, arcs_, session_.bands), resolution);
  } catch (const Error&) {
    return false;  // a covariance LAMBDA refuses: stay float this epoch
  }
  if (!r.final.fixed) return false;
  ++stats_.fixingValidated;
  std::vector<std::size_t> added;
  for (std::size_t j = 0; j < r.final.fixedIndices.size(); ++j) {
    const DdAmbiguity& dd = dds[static_cast<std::size_t>(r.final.fixedIndices[j])];
    addHold(dd.arc, dd.refArc, r.final.integers(static_cast<Eigen::Index>(j)));
    added.push_back(holds_.size() - 1);
  }
  solve();
  // Take the new holds back where the held head carriers do not agree with them.
  std::set<int> heldArcs;
  for (const std::size_t h : added) {
    heldArcs.insert(holds_[h].arc);
    heldArcs.insert(holds_[h].refArc);
  }
  bool agree = true;
  for (const auto& f : head.factors)
    if (f.kind == FactorKind::Carrier && (heldArcs.count(f.arc) || heldArcs.count(f.refArc)) &&
        std::abs(evaluate(f).normalized) > options_.smoother.fixedResidualLimit)
      agree = false;
  if (!agree) {
    for (auto it = added.rbegin(); it != added.rend(); ++it) {
      problem_->RemoveResidualBlock(holds_[*it].block);
      holds_.erase(holds_.begin() + static_cast<std::ptrdiff_t>(*it));
    }
    stats_.holdsTakenBack += added.size();
    solve();
    return true;
  }
  for (const std::size_t h : added) join(holds_[h].arc, holds_[h].refArc);
  stats_.holds += added.size();
  lastRatio_ = r.final.ratio;
  return true;
}

ceres::ResidualBlockId WindowSmoother::addHold(int arc, int refArc, double integer) {
  const double sigma = options_.smoother.problem.holdSigma;
  const ceres::ResidualBlockId block = problem_->AddResidualBlock(
      factors::DdAmbiguityHoldFactor::Create(integer, sigma), nullptr, &arcs_[arc].value, &arcs_[refArc].value);
  holds_.push_back(Hold{arc, refArc, block});
  return block;
}

EpochSolution WindowSmoother::solutionOf(const Slot& slot, bool current) const {
  EpochSolution e;
  e.time = slot.epoch.time;
  e.position = Eigen::Map<const Eigen::Vector3d>(slot.state.position);
  e.velocity = Eigen::Map<const Eigen::Vector3d>(slot.state.velocity);
  if (hasImu()) {  // the IMU state's antenna (the covariance is the IMU point's: the arm is ~0.1 m)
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
  std::vector<int> arcsOut;
  for (std::size_t id = 0; id < arcInProblem_.size(); ++id)
    if (arcInProblem_[id] && arcs_[static_cast<int>(id)].lastEpoch <= front.index) {
      blocks.push_back(&arcs_[static_cast<int>(id)].value);
      arcsOut.push_back(static_cast<int>(id));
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
  for (const int id : arcsOut) arcInProblem_[static_cast<std::size_t>(id)] = false;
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

void WindowSmoother::join(int a, int b) {
  const int ra = classOf(a), rb = classOf(b);
  if (ra != rb) fixedClass_[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
}

FactorResidual WindowSmoother::evaluate(const FactorRecord& record) const {
  return evaluateFactor(*problem_, record, losses_.activeLossOf(record.kind));
}

}  // namespace slipguard::graph
