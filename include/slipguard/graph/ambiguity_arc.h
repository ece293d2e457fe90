#pragma once
// Ambiguity arcs: one float single-differenced (rover - base) ambiguity per satellite, signal
// and stretch of continuous tracking. An arc is a first-class object because several parts of
// the smoother change them: the session opens one at the first observation, at a loss-of-lock
// indicator, at a pre-screen's slip flag, after a gap (a signal not tracked at the previous
// epoch, or missing longer than the gap limit), and where the receiver's half-cycle flag (LLI
// bit 1: the carrier may be off by half a cycle until the receiver resolves it, and it shifts
// the phase by that half when it does) is set or cleared -- the flagged stretch is an arc of its
// own that stays float, the arc after the flag clears is an integer one with no repair tried; the slip stage splits one at a slip epoch and
// merges two again with an integer offset (through the carriers' ArcLink: the problem is then
// rebuilt, graph/slip_stage.h); the fixing step holds double differences of arcs at integers.
#include "slipguard/core/time.h"
#include "slipguard/gnss/types.h"
#include "slipguard/graph/session_observations.h"

#include <deque>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace slipguard::graph {

enum class ArcStart { First, LossOfLock, PreScreen, Gap, Split, HalfCycle };
const char* toString(ArcStart start);

struct AmbiguityArc {
  int id = -1;
  gnss::SatId sat;
  char band = '1';
  std::string code, baseCode;  // rover and base carrier codes
  double wavelength = 0;       // m, the satellite's own (GLONASS: of its channel)
  ArcStart start = ArcStart::First;
  std::optional<PreScreenFlag> preScreen;  // PreScreen: the screen that flagged it, its statistic and threshold
  int previous = -1;     // the arc of the same satellite and signal before this one (-1: none)
  bool floatOnly = false;  // never fixed (its first carrier's floatOnly: a half-cycle slip, or GLONASS;
                           // or its carriers flagged with a half-cycle ambiguity, LLI bit 1)
  bool halfCycleFlagged = false;  // its carriers carry LLI bit 1 (the arc ends where the flag changes)
  int firstEpoch = -1, lastEpoch = -1;  // session epoch indices, inclusive
  int epochs = 0;                       // epochs observed
  double value = 0;                     // cycles: the parameter block Ceres estimates
  double initialSum = 0;                // sum of (SD phase - SD code / lambda) over the arc
  int initialCount = 0;                 // epochs in that sum (with a code)
  /// The initial value: the mean of SD phase - SD code / lambda (the SD receiver clock is in
  /// both and cancels; what remains is N plus code noise over the arc).
  double initialValue() const { return initialCount > 0 ? initialSum / initialCount : 0.0; }

  /// Fixing group: arcs of one system and signal pair have integer differences (not GLONASS's
  /// FDMA arcs, which are float-only).
  std::string group() const { return std::string(1, sat.systemChar()) + code + "/" + baseCode; }
  /// GLONASS FDMA: a wavelength of its own, so its DDs are no integers (float-only, no repair).
  bool fdma() const { return gnss::isFrequencyDivision(sat.system, code); }
};

class AmbiguityArcs {
 public:
  /// `maxGapSeconds`: a signal missing longer than this starts a new arc even if it was
  /// tracked at the previous epoch index (epochs dropped from the session).
  explicit AmbiguityArcs(double maxGapSeconds) : maxGap_(maxGapSeconds) {}

  /// The arc of `carrier` at session epoch `epoch` (time `t`): the open arc of its satellite
  /// and signal, or a new one at a loss of lock, a pre-screen flag, after a gap, or at the first
  /// observation, or where its half-cycle flag (LLI bit 1) changes. The carrier's ArcLink
  /// overrides: Break always starts an arc (ArcStart::Split), Continue keeps the open one
  /// through flags and gaps (never across a half-cycle flag's change).
  int observe(const CarrierSingleDifference& carrier, int epoch, const GpsTime& t);

  AmbiguityArc& operator[](int id) { return arcs_.at(static_cast<std::size_t>(id)); }
  const AmbiguityArc& operator[](int id) const { return arcs_.at(static_cast<std::size_t>(id)); }
  std::size_t size() const { return arcs_.size(); }
  std::deque<AmbiguityArc>::iterator begin() { return arcs_.begin(); }
  std::deque<AmbiguityArc>::iterator end() { return arcs_.end(); }
  std::deque<AmbiguityArc>::const_iterator begin() const { return arcs_.begin(); }
  std::deque<AmbiguityArc>::const_iterator end() const { return arcs_.end(); }

 private:
  using Key = std::tuple<gnss::SatId, std::string, std::string>;
  struct Open {
    int arc;
    int lastEpoch;
    GpsTime lastTime;
  };
  double maxGap_;
  std::deque<AmbiguityArc> arcs_;  // a deque: arcs' values are Ceres parameter blocks, their addresses must stay put
  std::map<Key, Open> open_;
};

}  // namespace slipguard::graph
