#pragma once
// Integer-level check of a solve's fixed double differences (`slipguard evaluate --ambiguities`).
//
// What ambiguities.csv's fixed_dd_cycles means (batch and window alike): N(arc) - N(ref_arc),
// each N the arc's single-differenced (rover - base) integer ambiguity as it holds at the arc's
// first epoch (first_gpst). A batch arc runs on across the slips it repaired (their cycles are
// taken off the carrier after them), so its integer stays the one at its start; a window arc ends
// at every slip and a repair holds the new arc against the old one, so the new arc's integer is
// the one after the slip and the DD to the old arc is the repair. One convention applies to
// both: the SD integers of every arc of a system and signal share one common shift, which no DD
// sees; after a whole-sky outage repaired as a common shift (slips.csv note common_shift: the
// pivot's jump rounded, an arbitrary integer) every arc that starts later carries that group's
// extra shift k = repaired - true jump. The truth is therefore, for an arc starting at t,
//   T(arc) = truth(rover, sat, signal, t) - truth(base, sat, base_signal, t) + sum of k over the
//            common-shift repairs of its group (system, signal) at or before t,
// and the fixed DD is right when it equals T(arc) - T(ref_arc).
#include "slipguard/core/time.h"
#include "slipguard/io/solution_scoring.h"

#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace slipguard::io {

/// A row of ambiguities_truth.csv (`gpst,receiver,sat,signal,integer`): the integer ambiguity of
/// one receiver's carrier from `time` on, until the next row of the same carrier.
struct AmbiguityTruth {
  GpsTime time;
  std::string receiver;  // rover | base
  std::string sat, signal;
  long integer = 0;
};
std::vector<AmbiguityTruth> readAmbiguitiesTruthCsv(const std::string& path);

/// The part of an ambiguities.csv row that the check needs.
struct AmbiguityArcRow {
  int arc = -1, refArc = -1;
  std::string sat, signal, baseSignal;
  GpsTime first, last;
  std::optional<long> fixedDd;  // empty: float (or GLONASS)
  std::optional<double> floatDd, sigma;  // the float DD and its sigma, cycles (where written)
};
/// Reads ambiguities.csv (`arc,sat,signal,base_signal,first_gpst,last_gpst,...,ref_arc,...,fixed_dd_cycles`).
std::vector<AmbiguityArcRow> readAmbiguitiesCsv(const std::string& path);

/// The true integer of a fixed DD (arc against ref), or nullopt where it is not known.
using DdTruth = std::function<std::optional<long>(const AmbiguityArcRow& arc, const AmbiguityArcRow& ref)>;

struct WrongDd {
  AmbiguityArcRow arc, ref;
  long fixed = 0, truth = 0;  // offset = fixed - truth
};

struct AmbiguityScore {
  std::size_t fixedDd = 0;  // rows with a fixed DD against another arc
  std::size_t right = 0, wrong = 0, unknown = 0;
  std::vector<WrongDd> wrongDds;
  // The fixed DDs' float minus true integer in their own sigmas (a calibrated covariance: RMS 1),
  // over those with a known truth and a float and sigma written; NaN where there is none.
  double normalizedFloatErrorRms = std::numeric_limits<double>::quiet_NaN();
  std::size_t normalizedFloatErrors = 0;
};

/// Scores every fixed DD of `rows` (rows whose ref_arc is the arc itself are the references).
AmbiguityScore scoreFixedDds(const std::vector<AmbiguityArcRow>& rows, const DdTruth& truth);

/// Truth integers over time per (receiver, sat, signal).
class AmbiguityTruthTable {
 public:
  explicit AmbiguityTruthTable(const std::vector<AmbiguityTruth>& records);
  /// The integer of the carrier at t (the last record at or before t), nullopt before the first.
  std::optional<long> at(const std::string& receiver, const std::string& sat, const std::string& signal,
                         const GpsTime& t) const;
  /// Rover minus base on (signal, baseSignal) at t.
  std::optional<long> singleDifference(const std::string& sat, const std::string& signal, const std::string& baseSignal,
                                       const GpsTime& t) const;

 private:
  std::map<std::tuple<std::string, std::string, std::string>, std::vector<std::pair<GpsTime, long>>> rows_;
};

/// A common-shift repair of one group: its system and signal, its time and its extra shift k.
struct CommonShift {
  char system = 0;
  std::string signal;
  GpsTime time;
  long cycles = 0;
};
/// The common-shift repairs of slips.csv (note common_shift, repaired) scored against the truth:
/// per group and epoch, k = repaired - true SD jump, the value most of the group's repairs agree
/// on (a repair that disagrees is wrong in DD). Base signals are taken equal to the rover's.
std::vector<CommonShift> commonShifts(const std::vector<SlipDecision>& decisions, const AmbiguityTruthTable& truth,
                                      const std::vector<AmbiguityArcRow>& rows);

/// The DD truth of a simulation: T(arc) - T(ref) as the header above defines it (it refers to
/// `truth`, which must outlive it).
DdTruth simulatedDdTruth(const AmbiguityTruthTable& truth, std::vector<CommonShift> shifts);

}  // namespace slipguard::io
