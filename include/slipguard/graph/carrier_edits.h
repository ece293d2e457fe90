#pragma once
// Edits of a session's carrier observations that the slip stage makes: a repair shifts one
// satellite's single-differenced carrier by an integer over a stretch of epochs (its carrier
// single differences and every carrier DD it is in, as the satellite or as the reference), and
// a link tells the arcs to break or to continue at one epoch (ambiguity_arc.h).
#include "slipguard/graph/session_observations.h"

#include <string>

namespace slipguard::graph {

/// Adds `cycles` to the SD carrier of `sat` on rover signal `code` at epochs [first, last].
void shiftCarrier(Session& session, const gnss::SatId& sat, const std::string& code, int first, int last, double cycles);

/// Removes the carrier `code` of `sat` at epochs [first, last]: its single differences and its
/// carrier DDs (value and covariance row and column). Only where `sat` is nowhere the set's
/// reference in that span (removing a reference would mean differencing the set again): false,
/// and nothing changed, if it is.
bool dropCarrier(Session& session, const gnss::SatId& sat, const std::string& code, int first, int last);

/// Sets the ArcLink of `sat`'s carrier `code` at `epoch`; false if the epoch does not observe it.
bool setArcLink(Session& session, const gnss::SatId& sat, const std::string& code, int epoch, ArcLink link);

}  // namespace slipguard::graph
