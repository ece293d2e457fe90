#pragma once
// Adds integer cycle slips to the carrier phases of real observations, so the slip detectors can
// be scored on real data (`slipguard inject-slips`). A slip of k cycles on satellite s, signal L
// at epoch i adds k to the L value of s at epoch i and at every later epoch where s has L (the
// rest of the arc, and the arcs after an outage too: a new arc gets a new ambiguity anyway). LLI
// and SSI are left as they were: the point is slips that no receiver flagged. A phase of exactly
// 0.000, which some receivers write for "no phase", counts as absent and is never moved.
//
// Signals are RINEX 3 codes as the reader exposes them; a RINEX 2 file's L1 / L2 are read as
// L1C / L2W for GPS (L2 is L2X where the file has C2 but no P2), see mapRinex2Codes.
//
// Slip list (--slips): comma-separated items WHEN:SAT:SIGNAL:CYCLES, WHEN being either the epoch's
// GPST seconds ("1403252718", "1403252718.5") or "@" and its 0-based index among the file's
// epochs ("@120"); CYCLES a non-zero integer. Example: "1403252718:G05:L1C:3,@120:E11:L5Q:-2".
#include "slipguard/core/time.h"
#include "slipguard/gnss/types.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace slipguard::gnss {

/// One item of a slip list, as written (not yet matched to a file's epochs).
struct SlipRequest {
  std::optional<std::size_t> epochIndex;  // "@N"
  GpsTime time;                           // GPST seconds, when epochIndex is empty
  SatId sat;
  std::string signal;  // "L1C"
  long cycles = 0;
  std::string text;    // the item as given, for messages
};

/// One slip placed on an epoch of the file.
struct InjectedSlip {
  std::size_t epochIndex = 0;
  GpsTime time;
  SatId sat;
  std::string signal;
  long cycles = 0;
};

/// Parses a slip list; throws slipguard::Error naming the malformed item.
std::vector<SlipRequest> parseSlipList(const std::string& text);

/// Places each request on its epoch (a GPST time matches an epoch within 1 ms). Throws
/// slipguard::Error for an epoch the file lacks, a satellite or signal that the file never has,
/// a satellite or signal not observed (no carrier value) at that epoch, a signal that is not a
/// carrier phase, or two slips of one satellite and signal at one epoch.
std::vector<InjectedSlip> placeSlipRequests(const std::vector<SlipRequest>& requests,
                                            const std::vector<ObservationEpoch>& epochs);

struct RandomSlipOptions {
  std::size_t count = 0;       // slip events; one event is one satellite at one epoch
  std::uint64_t seed = 0;
  long maxCycles = 10;         // |cycles| uniform in 1..maxCycles, sign uniform
  std::vector<std::string> signals;  // carriers that may slip ("L1C", ...); empty: every carrier
  double bothBandsProbability = 0.0;  // chance that an event slips all eligible carriers of its
                                      // satellite by the same jump, instead of one
  std::optional<GpsTime> start, end;  // only epochs in [start, end]
};

/// Draws `count` events: an epoch uniformly among the epochs in range that still have a
/// satellite without an event, a satellite uniformly among those with an eligible carrier there,
/// then one carrier uniformly (or all, with bothBandsProbability). So no satellite and signal
/// slips twice at one epoch. The same seed gives the same slips (mt19937_64 with integer draws
/// of our own, not the standard library's distributions, which differ between libraries).
/// Throws slipguard::Error if a signal is no carrier of the file, or if there are fewer
/// (epoch, satellite) pairs with an eligible carrier than `count`.
std::vector<InjectedSlip> drawRandomSlips(const RandomSlipOptions& options, const std::vector<ObservationEpoch>& epochs);

/// Adds each slip's cycles to its carrier from its epoch on. Slips must come from
/// placeSlipRequests or drawRandomSlips on the same epochs.
void applySlips(const std::vector<InjectedSlip>& slips, std::vector<ObservationEpoch>& epochs);

/// True for a carrier-phase code ("L1C"); RINEX 3 phase codes start with 'L'.
inline bool isCarrierPhaseCode(const std::string& code) { return code.size() == 3 && code[0] == 'L'; }

}  // namespace slipguard::gnss
