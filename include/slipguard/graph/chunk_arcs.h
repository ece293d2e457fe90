#pragma once
// Session-wide ambiguity arcs of a chunked batch (graph/chunked_run.h). Each chunk's arcs are
// pieces; a piece that shares epochs of the overlap with a piece of the previous chunk on the
// same carrier (satellite, rover and base code) continues that piece's session arc.
//
// Integers, as ambiguities.csv means them (io/ambiguity_scoring.h): an arc's N is its SD integer
// at its first epoch, and the raw carrier's SD integer at t is N + the arc's repaired slips at or
// before t (a batch arc runs on across its repairs, their cycles taken off the carrier after
// them). A piece's offset is N(piece) - N(session arc), both at their own first epochs: from the
// raw integer at the first epoch t both pieces hold,
//   offset(next) = offset(prev) + repairs(prev, <= t) - repairs(next, <= t).
// Within one fixing component (one reference arc) of one chunk, W(piece) = DD(piece) - offset
// is N(session arc) - N(chunk's reference piece), so W(a) - W(b) is a session-wide integer
// difference that both chunks must agree on (compareIntegers).
#include "slipguard/core/time.h"
#include "slipguard/gnss/types.h"

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace slipguard::graph {

class SessionProblem;
struct SmootherResult;

/// One chunk's arc, as the stitching needs it.
struct ArcPiece {
  int arc = -1;  // its id in the chunk
  gnss::SatId sat;
  std::string code, baseCode;
  GpsTime first, last;
  int firstEpoch = 0, lastEpoch = 0;  // the chunk's epoch indices
  std::string start;                  // how it started (ambiguity_arc.h ArcStart)
  bool fdma = false;
  int ref = -1;        // its component's reference arc (chunk id; itself where it is one)
  bool fixed = false;  // its DD to ref held (a fixed component's reference too)
  std::optional<double> floatDd, sigma;  // cycles; empty for a reference and for FDMA arcs
  std::optional<long long> fixedDd;      // empty: float (0 for a fixed reference)
  std::vector<std::pair<GpsTime, long long>> repairs;  // the chunk's repaired slips on it
  // Set by matchPieces:
  int sessionArc = -1;
  long long offset = 0;   // N(piece) - N(session arc)
  int previousPiece = -1;  // index of the piece of the previous chunk it continues (-1: none)
};

/// The pieces of a solved chunk (arcs, their fixing and slip repairs).
std::vector<ArcPiece> arcPiecesOf(const SessionProblem& problem, const SmootherResult& result);

/// Cycles repaired on the piece at or before t.
long long repairsUpTo(const ArcPiece& piece, const GpsTime& t);

/// Links each piece of `next` to the piece of `previous` on its carrier with which it shares the
/// longest time span (sessionArc and offset carried over), or gives it a new session arc
/// (nextSessionArc, then incremented).
void matchPieces(const std::vector<ArcPiece>& previous, std::vector<ArcPiece>& next, int& nextSessionArc);

struct ChunkAgreement {
  std::size_t shared = 0;       // pieces of `next` that continue one of `previous`
  std::size_t compared = 0;     // session-wide integer differences both chunks fixed
  std::size_t disagreeing = 0;  // ... that differ
  std::vector<std::string> examples;  // the first few disagreements, readable
};

/// For matched pieces fixed in both chunks, grouped by their components in the two chunks: every
/// piece's W against the group's first (the pivot) in one chunk equals that in the other.
ChunkAgreement compareIntegers(const std::vector<ArcPiece>& previous, const std::vector<ArcPiece>& next);

}  // namespace slipguard::graph
