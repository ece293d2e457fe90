#pragma once
// `slipguard solve` end to end: read the session, build the problem, smooth, write the outputs.
// A batch session longer than one chunk (chunk_s) is solved chunk by chunk (graph/chunked_run.h).
#include "slipguard/core/warnings.h"
#include "slipguard/graph/batch_smoother.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/io/solve_config.h"

namespace slipguard::graph {

struct SolveRunReport {
  std::size_t epochs = 0, fixedEpochs = 0, floatEpochs = 0, codeOnlyEpochs = 0, bridgedEpochs = 0;
  std::size_t arcs = 0, ddAmbiguities = 0, fixedAmbiguities = 0;
  double ratio = 0, totalSeconds = 0;
  bool converged = true;
  std::size_t unsettledSolves = 0;  // window mode: per-epoch solves that ended on the budget still moving
  std::string fixingReason;
};

/// An IMU session's GNSS epochs: those outside the IMU's span dropped (counted warnings; fewer
/// than two left is an error), IMU-only states inserted in gaps up to max_imu_bridge_s.
void fitSessionToImu(Session& session, const ImuSession& imu, const io::SolveConfig& config, WarningLog& warnings);

/// Solves `config` and writes its outputs into config.outputDir. Throws slipguard::Error for
/// bad input (before anything is written).
SolveRunReport runSolve(const io::SolveConfig& config, WarningLog& warnings, const io::ProgressFn& progress = {});

}  // namespace slipguard::graph
