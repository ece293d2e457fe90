#pragma once
// The sliding-window smoother (`mode: window`): the factors of the batch problem (graph/
// epoch_factors.h), added one epoch at a time to a fixed-lag window of the last `windowSeconds`.
//
// Per epoch (add()):
//   1. a new state, predicted from the one before (position + velocity dt), or the SPP at the
//      start; new ambiguity arcs (LLI, pre-screen flag, gap: graph/ambiguity_arc.h) get the value
//      that zeroes their carrier residual at the prediction, and the weak 100-cycle prior;
//   2. its DD code, carrier and Doppler factors and the motion factor to the state before;
//   3. a robust solve within a time and iteration budget (the first epoch plain first);
//   4. slips the pre-screens missed: a carrier of the new epoch whose residual is beyond the
//      test threshold while its satellite's other DDs agree starts a new arc; every new arc whose
//      earlier arc is still in the window (LLI, pre-screen, gap, this test) waits for its jump
//      to be determined: those with sigma below slipRepairMaxSigma are decided by the batch's
//      rule (arc_jumps.h resolveArcJumps: LAMBDA, ratio, success rate, model test), the two arcs
//      tied by the validated integer (repaired; 0: rejected); where every arc of a signal
//      broke at once (a whole-sky outage) the jumps' differences are resolved jointly and the
//      common shift rounded; an arc whose earlier one leaves the window undecided stays new;
//   5. the window's information matrix (Jacobian of every residual at the solution, dense: the
//      window is small) gives the marginal covariance of the head position and the arcs;
//      integer resolution of the DDs not yet held (LAMBDA wide-lane first, ratio and success
//      rate, partial), fix-and-hold: validated DDs get hold factors, kept while the arcs live;
//      a new hold whose head carriers disagree with it beyond 4 sigma is taken back at once;
//   5b. every hold still in the window is checked again each epoch (recheckHolds): the held arc's
//      DD carriers against its class over the whole window, twice their Cauchy cost (u^2 where
//      small) against the chi-square quantile of their count at holdRecheckFalseAlarm; of the
//      failing holds the one with the largest rise per factor (the others wait a check); it
//      (a wrong integer the head test let through, or a slip repair rounded wrongly) is released,
//      its classes rebuilt from the other holds, and the window solved again, before its arcs
//      leave the window and the hold would go into the marginalisation prior for good;
//   6. the head solution: fixed where held DDs of more than minFixedPerEpoch satellites observe it
//      (as batch mode), float, or code only;
//   7. states older than the window are marginalised (graph/marginalization.h: Schur complement
//      into one linear prior with first-estimate Jacobians), with the arcs no later state observes;
//      their smoothed ("lagged") solution is kept.
// With a window longer than the session nothing is marginalised and the final states are the
// batch problem's float solution (same factors, same values).
#include "slipguard/graph/batch_smoother.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/graph/epoch_factors.h"
#include "slipguard/graph/marginalization.h"
#include "slipguard/graph/normal_equations.h"

#include <ceres/ceres.h>
#include <ceres/manifold.h>

#include <Eigen/Geometry>

#include <deque>
#include <functional>
#include <map>
#include <set>
#include <tuple>
#include <memory>
#include <optional>
#include <vector>

namespace slipguard::graph {

struct WindowOptions {
  SmootherOptions smoother;           // factor tuning, integer resolution, fixed-epoch tests
  double windowSeconds = 10.0;
  int maxIterations = 10;             // per epoch
  // Each epoch starts within centimetres (the prediction, the last solution): near Gauss-Newton
  // steps from the first iteration. Ceres' default (1e4) damps the first steps so much that the
  // budget ran out while an IMU window's attitude settled (sim_drive_a with the cluster: 96.1 %
  // fixed with it, 99.2 % with this).
  double initialTrustRegionRadius = 1e8;
  double maxSolverSeconds = 0.0;      // per solve (Ceres' wall-clock limit; 0: none, so results do
                                      // not depend on the machine's speed: the iterations bound it)
  bool slipRepair = true;
  bool fixAmbiguities = true;         // false: float only (tests compare with the batch float solve)
  double slipThresholdSigma = 6.0;    // |normalised carrier residual| of a slipped carrier
  double slipRepairMaxSigma = 0.1;    // cycles: the jump must be determined this well to be repaired
  double slipJointMaxSigma = 0.25;    // cycles: jumps tried jointly in differences (whole-sky outages)
  double pendingArcKeepSeconds = 10.0;  // an ended arc a jump decision waits on stays this long after the break
  gnss::AmbiguityResolutionOptions slipValidation{3.0, 0.999, 1};  // ratio, success rate, min fixed
  double slipModelFalseAlarm = 1e-3;  // the jumps' fit to their integers (the batch's, arc_jumps.h)
  double slipJumpSigmaFloor = 0.02;   // cycles (the batch's)
  // IMU sessions (options.smoother.problem.imu set; it must outlive the smoother): the states
  // carry attitude and biases, consecutive states are tied by the preintegrated IMU factor and
  // the bias random walk, each new state is the IMU's prediction from the one before, and the
  // first starts at this attitude (body -> ECEF) and bias, with the batch's weak priors on them.
  Eigen::Quaterniond initialAttitude = Eigen::Quaterniond::Identity();
  // Across a gap of the IMU log (ImuSession::gaps): the motion model's white-noise acceleration
  // (smoother.problem.motionQ*) on position and velocity and an attitude random walk of this
  // density (rad^2/s: 0.45 rad over 2 s, a turn the vehicle may make) tie the states instead.
  double imuGapAttitudeQ = 0.1;
  ins::ImuBias initialBias = ins::ImuBias::Zero();
  double holdRecheckFalseAlarm = 1e-6;  // per hold and epoch (a correct hold released costs fixed epochs)
  // Test hook: may change the integer of a slip repair before it is held (a test forces a wrong
  // one to show the re-check releases it).
  std::function<void(int arc, int previous, double& integer)> repairHook;
};

/// A break of an arc whose earlier arc was still in the window (an LLI, a pre-screen flag, a gap,
/// or the window's own residual test: detector "window_residual") and what became of it.
struct WindowSlip {
  SlipDecisionRecord decision;  // status new_arc until repaired
  int epochIndex = 0;           // epoch counter of the new arc's first epoch
  int repairLatencyEpochs = -1; // epochs from the slip to the repair (0: at its own epoch)
};

struct WindowStatistics {
  std::size_t epochs = 0, marginalized = 0, arcs = 0, holds = 0, holdsTakenBack = 0;
  std::size_t holdsReleased = 0;  // by the per-epoch re-check (after they were accepted)
  std::size_t solves = 0, solverIterations = 0;
  std::size_t ceresSolves = 0;
  std::size_t imuGapStates = 0;  // states tied to the one before across an IMU gap (no IMU factor)  // solves handed from Gauss-Newton to Ceres' Levenberg-Marquardt
  std::size_t fixingAttempts = 0, fixingValidated = 0, solvesNotConverged = 0, covarianceFailures = 0;
  std::size_t outliersDownWeighted = 0;
  int maxPriorRows = 0;
  // Seconds spent, over all epochs: adding states and factors (with the IMU's preintegration),
  // solving (every solve, the fixing's and slips' included; linearize's time is not in it),
  // linearising for the covariance, marginalising.
  double buildSeconds = 0, solveSeconds = 0, linearizeSeconds = 0, marginalizeSeconds = 0;
};

class WindowSmoother {
 public:
  /// `session` gives the base position, bands and interval (no epochs needed).
  WindowSmoother(const Session& session, const WindowOptions& options);
  ~WindowSmoother();
  WindowSmoother(const WindowSmoother&) = delete;
  WindowSmoother& operator=(const WindowSmoother&) = delete;

  /// Adds the next epoch (later than the one before), solves, fixes; returns the head state's
  /// solution. An epoch marked imuOnly (a GNSS gap of an IMU session, or a rover epoch without
  /// base) gets a state with the IMU factors alone: its prediction, Q = 7. The states that the
  /// new head pushes out of the window stay until marginalizeLeaving() (called first by the next
  /// add() if not before): a real-time caller writes the head's answer, then marginalises.
  EpochSolution add(const SessionEpoch& epoch);
  /// Marginalises the states older than the window behind the head (their lagged solutions
  /// then wait in takeLagged()).
  void marginalizeLeaving();
  /// The smoothed solutions of the states that left the window since the last call.
  std::vector<EpochSolution> takeLagged();
  /// At the end of the input: the states still in the window, as lagged solutions.
  std::vector<EpochSolution> finish();

  const WindowStatistics& statistics() const { return stats_; }
  const std::vector<WindowSlip>& slips() const { return slips_; }
  std::size_t statesInWindow() const { return window_.size(); }
  /// The oldest state's time (the IMU samples before it are no longer needed); none when empty.
  std::optional<GpsTime> oldestStateTime() const;
  /// Every arc so far (values as last solved, or as marginalised), its first and last epoch's
  /// time, and its fixed class: arcs of one class have differences held at integers (the class
  /// is named by its lowest arc id).
  const AmbiguityArcs& arcs() const { return arcs_; }
  std::pair<GpsTime, GpsTime> arcSpan(int arc) const { return arcSpan_.at(static_cast<std::size_t>(arc)); }
  int fixedClassOf(int arc) const { return classOf(arc); }
  /// The integer N(arc) - N(its class's lowest arc) that the holds joining them add up to: the
  /// DD integer of the two arcs as they were held, whether or not both are still in the window
  /// (the values of an arc that left it are as marginalised, while the SD ambiguities' common
  /// shift, which no DD sees, goes on moving in the window: value differences across that time
  /// are no DD).
  long long heldDifferenceToClass(int arc) const;
  /// The arc still has its parameter in the window.
  bool inWindow(int arc) const { return activeArcs_.count(arc) > 0; }
  /// Test access: the current problem.
  ceres::Problem& problem() { return *problem_; }

 private:
  struct Slot;
  struct Linearization;
  struct Hold {  // a DD (or a repaired slip: new arc - old arc) held at an integer
    int arc, refArc;
    ceres::ResidualBlockId block;
    double integer;  // value(arc) - value(refArc)
    std::optional<std::size_t> slip;  // a slip repair: its record in slips_
  };
  struct PendingSlip {  // an arc that may continue an earlier one of its carrier
    int arc, previous;
    std::size_t slip;  // index into slips_
  };
  void addState(const SessionEpoch& epoch);
  void addImuState(Slot& slot);
  bool hasImu() const { return options_.smoother.problem.imu != nullptr; }
  GnssStateBlocks gnssBlocks(Slot& slot) const;
  Eigen::Vector3d bodyRateOf(const Slot& slot) const;
  void addArcs(Slot& slot, std::vector<int>& newArcs);
  void addArcBlock(int arc, std::optional<SlipDecisionRecord> slip);
  void initialiseNewArcs(const Slot& slot, const std::vector<int>& newArcs);
  std::vector<double*> windowBlocks() const;  // every parameter block, states then arcs
  BlockLayout layout() const;
  void solve();
  void solveWithCeres();
  void detectSlips(Slot& slot);
  bool linearize(Linearization& out, bool allPositions = false);
  void decidePendingSlips(const Linearization& lin);
  /// True when it solved the problem again (it added holds, kept or took back).
  bool resolveAmbiguities(const Linearization& lin);
  ceres::ResidualBlockId addHold(int arc, int refArc, double integer);
  /// `current`: the slot's covariance is from the latest linearisation (else never fixed).
  EpochSolution solutionOf(const Slot& slot, bool current) const;
  void marginalizeOldest();
  int classOf(int arc) const;
  /// Joins the classes of a and b, held at N(a) - N(b) = integer (recorded in joins_).
  void join(int a, int b, long long integer);
  /// The classes again from the joins not released.
  void rebuildClasses();
  /// Step 5b; returns whether it released a hold (and solved again).
  bool recheckHolds();
  FactorResidual evaluate(const FactorRecord& record) const;

  WindowOptions options_;
  std::map<char, std::vector<char>> bands_;  // per system, the bands solved (wide-lane pairs)
  AmbiguityArcs arcs_;
  std::set<int> activeArcs_;  // arcs with a parameter block in the window (ascending: a fixed order)
  std::vector<std::pair<GpsTime, GpsTime>> arcSpan_;
  std::vector<int> fixedClass_;  // union-find over arcs: arcs whose differences are held at integers
  std::vector<long long> offsetToParent_;  // per arc: N(arc) - N(fixedClass_[arc]), from the holds
  GnssRobustLosses losses_;  // before the problem: it does not own them
  ceres::EigenQuaternionManifold quaternionManifold_;  // every attitude block's; outlives the problem
  std::unique_ptr<ceres::Problem> problem_;
  std::deque<std::unique_ptr<Slot>> window_;
  std::vector<EpochSolution> lagged_;
  std::vector<WindowSlip> slips_;
  std::vector<Hold> holds_;
  struct Join {
    int a, b;
    long long integer;
    bool released = false;
  };
  std::vector<Join> joins_;  // every join made, in order (classes are rebuilt from them)
  std::set<std::tuple<int, int, long long>> released_;  // (arc, refArc, integer) the re-check released: not held again
  std::vector<PendingSlip> pending_;
  WindowStatistics stats_;
  int nextIndex_ = 0;
  double lastRatio_ = 0;
  bool lastConverged_ = true;
  // What the problem was when the last solve linearised it (linearize() reuses that only if equal).
  struct ProblemFingerprint {
    std::vector<double*> layout;
    std::vector<double> values;
    int residualBlocks = 0;
    bool robust = false;
    bool operator==(const ProblemFingerprint& o) const {
      return layout == o.layout && values == o.values && residualBlocks == o.residualBlocks && robust == o.robust;
    }
  };
  ProblemFingerprint fingerprint() const;
  struct SolvedLinearization {
    std::unique_ptr<Linearization> linearization;
    ProblemFingerprint at;
  };
  std::optional<SolvedLinearization> solved_;
};

}  // namespace slipguard::graph
