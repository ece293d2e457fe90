#pragma once
// Integer ambiguity resolution of the whole batch. The float SD ambiguities and their joint
// marginal covariance come from the full problem (every epoch's information, forward and
// backward in time at once, sparse_covariance.h), so an arc is fixed with all the data that
// observed it: the batch fixes epochs a forward filter cannot.
//
// Double differences: arcs linked by carrier factors (the same system and signal, tracked at a
// common epoch, directly or through others) form a component; its longest arc is the reference
// and every other arc gives one DD ambiguity N_i - N_ref. Across components nothing is
// observable, so they are never differenced with each other. The DDs go to LAMBDA wide-lane
// first (pairs of the same satellites on the first two bands), with the ratio test, the
// bootstrapping success rate and partial fixing (gnss/ambiguity_resolution.h), in blocks of at
// most maxPerDecision DDs whose arcs start close in time (time_blocks.h), each block validated
// on its own marginal distribution (its success rate is that of its own integers; the joint
// one is at least the product). One LAMBDA over an hour's ~800 DDs spent most of the solve in
// its decorrelation (the cube of the count); the sessions of ../shared/data fit in one block.
#include "slipguard/gnss/ambiguity_resolution.h"
#include "slipguard/graph/session_problem.h"

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace slipguard::graph {

struct DdAmbiguity {
  int arc = -1, refArc = -1;
  double floatValue = 0;   // cycles, N_arc - N_ref
  double sigma = 0;        // cycles, from the batch's marginal covariance
  std::optional<double> fixed;  // the integer, when fixed
  double fit = 0;    // fixed: its share of its block's fit (a - z)^T Q^-1 (a - z) over the fixed DDs
  double ratio = 0;  // fixed: the ratio test of the block decision that fixed it
  int block = -1;    // its decision block
  bool released = false;  // fixed, then released by the hold check (batch_smoother.h)
};

struct AmbiguityFixing {
  bool fixed = false;
  std::string reason;            // why nothing (or not everything) was fixed
  std::vector<DdAmbiguity> dds;  // one per non-reference arc
  std::vector<int> refOf;        // per arc: its component's reference arc
  std::set<int> fixedArcs;       // arcs whose DD to their reference is held (references of fixed components too)
  int wideLanesFixed = 0;
  int decisionBlocks = 0;        // LAMBDA calls (time blocks of DDs)
  int failingModelTest = 0;      // DDs LAMBDA fixed whose float was too far from the integer (FixModelTest), over the attempts
  double ratio = 0, successRate = 0;  // the smallest ratio and the product of the success rates of the blocks that fixed
  double seconds = 0;            // covariance + search time
};

/// Wide-lane pairs (indices into `dds`): the DD of satellites (i, r) on the system's first band
/// and the DD of the same satellites on its second band, over overlapping arcs.
std::vector<std::pair<int, int>> wideLanePairs(const std::vector<DdAmbiguity>& dds, const AmbiguityArcs& arcs,
                                               const std::map<char, std::vector<char>>& bands);

/// The float-vs-integer test of each fixed DD: |a - z| / sqrt(sigma^2 + sigmaFloor^2) within the
/// two-sided normal quantile of falseAlarm; the DDs that fail leave their block and LAMBDA decides
/// the rest again (the first decision's other integers were chosen jointly with them), up to 4 times. The ratio test compares
/// integer candidates with each other, not with the float: a float solution biased as a whole (a
/// short session, the position decimetres off) can validate a partial set whose floats lie ten
/// sigmas from their integers. The floor: the covariance takes carrier noise as white, real
/// multipath is correlated over minutes (nagoya_static: the fixed DDs' floats 2.8 of their formal
/// sigmas RMS from the true integers), as the slip jumps' model test (arc_jumps.h). Measured with
/// the floor: nagoya's correct fixed DDs reach 5.5 (E19 L1C, 0.26 cycles off), cssrlib_078's 3.8;
/// the wrong ones of tests/graph/solve_blockage_test.cpp 7.5-8.4: hence 1e-9 (6.1), not 1e-6
/// (4.9), which left two of nagoya's right integers float. Until the covariance is calibrated
/// (the integrity issue's first item) this test catches only gross cases.
struct FixModelTest {
  double falseAlarm = 1e-9;
  double sigmaFloor = 0.02;  // cycles
};

/// Resolves the DD ambiguities of the solved float problem (does not change it).
AmbiguityFixing resolveBatchAmbiguities(SessionProblem& problem, const gnss::AmbiguityResolutionOptions& options,
                                        std::size_t maxPerDecision = 200, const FixModelTest& modelTest = {});

/// Adds a hold factor for every fixed DD of `fixing`.
void holdFixedAmbiguities(SessionProblem& problem, const AmbiguityFixing& fixing);

}  // namespace slipguard::graph
