#pragma once
// Scores a solution against truth, the way `slipguard evaluate` reports it: fix rate, horizontal
// and vertical RMS, the 95th percentile of the horizontal error, the share of fixed epochs that
// are more than 10 cm off ("wrong fixes"), and cycle-slip detection/repair counts.
#include "slipguard/core/time.h"
#include "slipguard/io/truth_file.h"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace slipguard::io {

/// One solution epoch: time, ECEF position and the RTKLIB quality flag (1 fix, 2 float, 5 single).
struct SolutionPoint {
  GpsTime time;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int quality = 0;
};

struct AccuracyScore {
  std::size_t epochs = 0;        // solution epochs with a truth to compare to
  std::size_t fixed = 0;
  double fixRate = 0.0;          // fixed / epochs
  double horizontalRms = 0.0;    // m, all scored epochs
  double verticalRms = 0.0;      // m
  double horizontalP95 = 0.0;    // m
  double wrongFixRate = 0.0;     // fixed epochs with a 3D error > wrongFixThreshold, / fixed
  // Epochs with Q = 7 (dead reckoning: slipguard's IMU-only states in GNSS gaps) are scored
  // apart and left out of everything above, which stays comparable with a GNSS-only solution.
  std::size_t bridged = 0;
  double bridgedHorizontalRms = 0.0, bridgedHorizontalMax = 0.0;  // m
};

/// `truthAt(t)` gives the true ECEF position at t, or nullopt where there is none (those
/// epochs are not scored). Errors are resolved in the local ENU frame of the truth.
AccuracyScore scoreAccuracy(const std::vector<SolutionPoint>& solution,
                            const std::function<std::optional<Eigen::Vector3d>(const GpsTime&)>& truthAt,
                            double wrongFixThreshold = 0.10);

/// A row of slips.csv as written by the smoother.
struct SlipDecision {
  GpsTime time;
  std::string sat, signal, detector, status;  // status: repaired | new_arc | rejected
  double statistic = 0.0, threshold = 0.0, floatJumpCycles = 0.0;
  std::optional<long> repairedCycles;          // empty where not repaired
  std::string note;                            // optional column: common_shift, half_cycle
};

/// Reads slips.csv (`gpst,sat,signal,detector,statistic,threshold,float_jump_cycles,repaired_cycles,status`).
std::vector<SlipDecision> readSlipsCsv(const std::string& path);

/// Injected slips of one size class (|cycles| 1, 2, 3-5, > 5): small slips are the hard ones.
struct SlipSizeScore {
  std::size_t injected = 0, detected = 0, repairedExact = 0;
};

/// The size classes in the order of SlipScore::bySize, named as in evaluate's JSON.
inline constexpr const char* kSlipSizeClasses[4] = {"1", "2", "3-5", ">5"};
/// Index of |cycles| in kSlipSizeClasses.
int slipSizeClass(long cycles);

/// Reacquisitions (truth kind "reacquisition") after outages of one length class.
struct ReacquisitionScore {
  std::size_t reacquired = 0, detected = 0, repairedExact = 0;
};

/// Outage length classes (seconds without the carrier), in the order of SlipScore::byOutage.
inline constexpr const char* kOutageClasses[6] = {"<=1", "<=2", "<=5", "<=10", "<=20", ">20"};
/// Index of an outage of `seconds` in kOutageClasses.
int outageClass(double seconds);

/// The outage before a reacquisition, in seconds, where known.
using OutageLookup = std::function<std::optional<double>(const SlipTruth&)>;

struct SlipScore {
  std::size_t injected = 0;       // truth slips of kind "injected"
  std::size_t detected = 0;       // injected slips with a kept decision (status != rejected)
  std::size_t repairedExact = 0;  // ... repaired with exactly the true number of cycles
  std::size_t falseAlarms = 0;    // decisions matching no truth slip (injected or reacquisition), any status
  std::size_t falseRejected = 0;  // ... of them rejected (cleared on the re-solve)
  std::size_t falseNewArcs = 0;   // ... left as new arcs (wrong new arcs)
  std::size_t falseRepairs = 0;   // ... repaired by a non-zero integer where nothing slipped
  std::size_t missed = 0;         // injected - detected
  SlipSizeScore bySize[4];        // injected slips by kSlipSizeClasses
  ReacquisitionScore byOutage[6]; // reacquisitions with a known outage, by kOutageClasses
};

/// The truth slips on carriers a solve observed at their time: an arc of its ambiguities.csv
/// (`sat`, `signal`, `first_gpst`, `last_gpst`) spans it. A slip on a satellite below the mask,
/// or on a signal or system not solved, cannot be detected and would count as missed.
std::vector<SlipTruth> slipsOnObservedCarriers(const std::vector<SlipTruth>& truth, const std::string& ambiguitiesCsv);

/// Matches decisions to truth by satellite, signal and time (within `timeTolerance` seconds).
/// Exact: repaired with the true number of cycles; for the re-acquisitions of a system and
/// signal whose repair set a common shift (a decision with note common_shift: every carrier of
/// the group was lost at once, so only DDs were observable), up to that group's common integer:
/// the repaired minus true cycles that most of the group's common_shift repairs share (scored
/// against the truth: a member that differs from the others is not exact).
/// Reacquisitions are sorted by outage length where `outageOf` gives it (slips_truth.csv does
/// not carry it: evaluate derives it from the rover's observation file).
SlipScore scoreSlips(const std::vector<SlipDecision>& decisions, const std::vector<SlipTruth>& truth,
                     double timeTolerance = 0.5, const OutageLookup& outageOf = {});

}  // namespace slipguard::io
