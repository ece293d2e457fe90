#pragma once
// The files `slipguard solve` writes into its output folder (DESIGN.md), each through
// io::AtomicFile so a failed run leaves none half-written:
//   solution.pos     RTKLIB format, Q 1 fix / 2 float / 4 code-only, sdn/sde/sdu from the
//                    batch's marginal covariance, ratio of the accepted ambiguity set;
//   states.csv       gpst, ECEF position and velocity, sigmas, Q, DD counts per epoch;
//   residuals.csv    every factor: residual (own units), sigma, normalised, robust weight, arc;
//   ambiguities.csv  every arc: satellite, signal, span, how it started, its reference, the
//                    float DD and its sigma, the fixed integer (empty when float);
//   slips.csv        one row per slip decision (slip_stage.h): time, satellite, signal, detector,
//                    its statistic and threshold, the float jump and its sigma, the repair, status;
//   summary.json     counts, fix rate, solver stages, timings, warnings.
#include "slipguard/core/warnings.h"
#include "slipguard/graph/batch_smoother.h"
#include "slipguard/io/json_writer.h"
#include "slipguard/io/pos_file.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace slipguard::graph {

struct SolveTimings {
  double readSeconds = 0, buildSeconds = 0, solveSeconds = 0, totalSeconds = 0;
};

/// The ENU (rows e, n, u) covariance of an epoch's position.
Eigen::Matrix3d enuCovariance(const EpochSolution& e);
/// The solution.pos row of an epoch (the ratio only where fixed), at the rover's marker: the
/// epoch's ARP less the antenna offset `roverDeltaHen` (up, east, north; Session::roverDeltaHen).
io::PosRecord posRecordOf(const EpochSolution& e, const Eigen::Vector3d& roverDeltaHen);
/// The .pos header line that says which point the rows are.
std::string solutionPointLine(const Eigen::Vector3d& roverDeltaHen);
/// summary.json's `solution_point`: marker or ARP, and both ends' antenna offsets.
io::JsonObject solutionPointSummary(const Session& session);

/// The .pos header lines (program, inputs, the point, mode, options).
std::vector<std::string> solutionPosHeader(bool imu, const io::SolveConfig& config, const Eigen::Vector3d& roverDeltaHen);
void writeSolutionPos(std::ostream& out, const SmootherResult& result, const io::SolveConfig& config,
                      const Eigen::Vector3d& roverDeltaHen);
// Each file's header line and rows, for writers that put rows of several problems into one
// file (the chunked batch, graph/chunked_run.h); the write*Csv functions are header + all rows.
void writeStatesHeader(std::ostream& out, bool imu);
void writeStatesRow(std::ostream& out, const EpochSolution& e, bool imu);
void writeStatesCsv(std::ostream& out, const SmootherResult& result);
/// The factors of epochs [firstEpoch, endEpoch) (endEpoch < 0: to the last); their arc column
/// through arcIds (indexed by the problem's arc id) where given.
struct ResidualSpan {
  int firstEpoch = 0, endEpoch = -1;
  const std::vector<int>* arcIds = nullptr;
};
void writeResidualsHeader(std::ostream& out);
void writeResidualRows(std::ostream& out, const SessionProblem& problem, const ResidualSpan& span);
void writeResidualsCsv(std::ostream& out, const SessionProblem& problem);
/// atmosphere.csv (written when the batch estimated any): gpst,sat,value_m per epoch and state.
void writeAtmosphereCsv(std::ostream& out, const SessionProblem& problem);
void writeSlipsHeader(std::ostream& out);
void writeSlipRow(std::ostream& out, const SlipDecisionRecord& d);
void writeSlipsCsv(std::ostream& out, const SlipStageResult& slips);
void writeAmbiguitiesCsv(std::ostream& out, const SessionProblem& problem, const AmbiguityFixing& fixing);
/// Every input file, in the .pos header's order: the rover's pieces, the base's, the nav files.
std::vector<std::string> inputFilesOf(const io::SolveConfig& config);

/// summary.json's `base_position`: the position used, where it came from (config or header) and
/// its distance from the base's own single-point solution (SessionReader's check).
io::JsonObject basePositionSummary(const Session& session);
/// summary.json's session block shared by the whole and the chunked batch: base_position,
/// solution_point, the reader's epoch counts, pre_screen_flags and the epochs by quality.
io::JsonObject& addSessionCounts(io::JsonObject& j, const Session& session, const io::JsonObject& preScreens,
                                 const EpochCounts& counts);
/// summary.json "antennas" (written only with antex: in the config): the ANTEX file, each end's
/// antenna as asked for and the file's entry used ("" where none: no correction at that end).
io::JsonObject antennaSummary(const Session& session, const io::SolveConfig& config);

io::JsonObject solveSummary(const Session& session, const SessionProblem& problem, const SmootherResult& result,
                            const io::SolveConfig& config, const SolveTimings& timings, const WarningLog& warnings);

/// All six into `config.outputDir` (created if missing): each to its temporary file first, and
/// renamed only when all six are written, so a failure leaves none of this run's files.
void writeSolveOutputs(const SessionProblem& problem, const SmootherResult& result, const io::SolveConfig& config,
                       const SolveTimings& timings, const WarningLog& warnings);

}  // namespace slipguard::graph
