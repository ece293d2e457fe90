#pragma once
// Multipath bursts (a reflection for a few seconds: centimetres on the carrier, metres on the
// code) set the slip detectors off at their start, inside and at their end, and cut an arc into
// pieces of a few epochs whose ambiguities the burst biases: the jumps between the pieces do not
// validate, and each piece would start a new float arc (sim_drive_2hz_bursts, GNSS-only: 205 of
// its 224 new arcs broken by a detector where nothing slipped were such runs). The slip stage
// takes a run of such pieces between two longer arcs of one carrier as one event: the pieces'
// carriers are dropped (carrier_edits.h dropCarrier) and the jump is decided once, across the
// stretch, between the arcs around it; a slip inside the stretch is that jump's integer.
#include "slipguard/graph/session_problem.h"

#include <functional>
#include <string>
#include <vector>

namespace slipguard::graph {

struct BurstStretchOptions {
  double maxPieceSeconds = 5.0;     // an arc shorter than this between two breaks is a piece
  double maxStretchSeconds = 10.0;  // first piece's start to the next long arc's start, at most
  // A burst grows from nothing (its first flag comes when it has grown): the epochs of the arcs
  // around the stretch next to it whose carrier DD residual is still above this many sigmas go
  // with it (up to maxPieceSeconds each side).
  double edgeResidualSigmas = 2.5;
};

struct BurstStretch {
  gnss::SatId sat;
  std::string code;
  int before = -1;                  // the arc before the stretch
  int firstEpoch = 0, lastEpoch = 0;  // epochs whose carrier is dropped (the pieces' span)
  int afterEpoch = 0;               // first epoch of the arc after it
  std::vector<int> breakEpochs;     // the breaks it replaces: each piece's first epoch and afterEpoch
};

/// The runs of pieces among `problem`'s arcs: consecutive arcs of one satellite and signal, each
/// started by a break (a split, a pre-screen's flag or a loss of lock, tracked without a gap),
/// each shorter than maxPieceSeconds, between a longer arc before and one after, where at least
/// one of the run's breaks is `undecided` (called with the arc a break starts). Each stretch
/// grows into the arcs around it over the epochs next to it that the burst still shows in
/// (edgeResidualSigmas), keeping at least one epoch of the arc after it.
std::vector<BurstStretch> findBurstStretches(const SessionProblem& problem, const BurstStretchOptions& options,
                                             double maxGapSeconds, const std::function<bool(int arc)>& undecided);

}  // namespace slipguard::graph
