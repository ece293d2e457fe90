#pragma once
// The jump between two consecutive arcs of one satellite and signal (a slip, a loss of lock, a
// re-acquisition): J = N_after - N_before in cycles, from the solved float problem and its
// marginal covariance. Where the carrier really jumped by k cycles, J is k plus the float
// estimation error; where nothing happened, J is 0. The arcs' common shift per system and
// signal (the SD parameterisation's null space) cancels in J as long as another arc of the
// group is tracked across the break. Where every arc of a group breaks at one epoch (a tunnel),
// the jumps' common shift is not observable (its sigma is the ambiguity priors'), but their
// differences are: they are resolved against the best-determined jump of the cluster (the
// pivot), which takes its float jump rounded, an arbitrary choice no DD can see -- the repaired
// ambiguities are continuous in every DD; the pivot's own integer is as good as the code.
//
// Validation (resolveArcJumps, per time block of jumps: resolveArcJumpBlocks): the jumps with
// sigma <= maxSigma go jointly to LAMBDA with the ratio test and the bootstrapping success rate
// (gnss/ambiguity_resolution.h), wide lane first for the two bands of one satellite breaking at one epoch, partial fixing for the rest: what
// validates gets its integer; the others stay float (new arcs, fixed later on their own).
// The ratio test only compares the best integers with the second best; the jumps of one epoch
// must also fit their integers: (J - k)^T Q^-1 (J - k) within the chi-square quantile of their
// number at modelFalseAlarm, else that epoch's jumps stay float (a bridge too long for the
// IMU's error model leaves its jumps biased by more than their sigma). The test adds
// jumpSigmaFloor^2 to each jump's variance: the covariance takes carrier noise as white, while
// real multipath, correlated over minutes, biases each arc's mean by millimetres (nagoya_static:
// float jumps 4-6 formal sigmas, 0.01-0.04 cycles, off their true integers).
#include "slipguard/gnss/ambiguity_resolution.h"
#include "slipguard/graph/session_problem.h"

#include <map>
#include <optional>
#include <vector>

namespace slipguard::graph {

struct ArcJump {
  int before = -1, after = -1;   // arc ids
  double floatCycles = 0, sigma = 0;
  std::optional<long long> integer;  // validated
  bool commonShift = false;  // a cluster's pivot: its integer is the rounded float (see below)
  double fit = 0;  // its share of its epoch's fit (J - k)^T Q^-1 (J - k) (the fit over the members)
};

/// The jumps grouped for their joint decisions (indices into `jumps`) by their break epochs
/// (time_blocks.h: one epoch's breaks, a tunnel's cluster, are decided as one).
std::vector<std::vector<std::size_t>> jumpBlocks(const std::vector<ArcJump>& jumps, const AmbiguityArcs& arcs,
                                                 int maxGapEpochs, std::size_t maxJumps);

/// Float jumps and their sigmas from the marginal covariance of the arcs involved (sparse, in
/// time order, each block's arcs kept together on the factor's pattern, sparse_covariance.h);
/// returns each block's joint covariance (cycles^2), nullopt if H is singular (jumps unchanged).
std::optional<std::vector<Eigen::MatrixXd>> estimateArcJumps(SessionProblem& problem, std::vector<ArcJump>& jumps,
                                                             const std::vector<std::vector<std::size_t>>& blocks);

struct ArcJumpValidation {
  double ratio = 0, successRate = 0;
  int tested = 0, validated = 0;
  int epochsFailingModelTest = 0;  // epochs whose validated jumps did not fit their integers
  double fitOfValidated = 0;       // sum of (J - k)^T Q^-1 (J - k) (Q without the floor) over the epochs that fit
  std::string reason;
};

ArcJumpValidation resolveArcJumps(std::vector<ArcJump>& jumps, const Eigen::MatrixXd& covariance, const AmbiguityArcs& arcs,
                                  const std::map<char, std::vector<char>>& bands,
                                  const gnss::AmbiguityResolutionOptions& options, double maxSigma,
                                  double modelFalseAlarm, double jumpSigmaFloor);

/// resolveArcJumps block by block, each validated on its own; the counts and the fit summed,
/// the ratio the smallest and the success rate the product over the blocks that fixed, the
/// reasons of those that did not joined.
ArcJumpValidation resolveArcJumpBlocks(std::vector<ArcJump>& jumps, const std::vector<std::vector<std::size_t>>& blocks,
                                       const std::vector<Eigen::MatrixXd>& covariances, const AmbiguityArcs& arcs,
                                       const std::map<char, std::vector<char>>& bands,
                                       const gnss::AmbiguityResolutionOptions& options, double maxSigma,
                                       double modelFalseAlarm, double jumpSigmaFloor);

}  // namespace slipguard::graph
