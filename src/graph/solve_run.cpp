#include "slipguard/graph/solve_run.h"

#include "slipguard/core/error.h"
#include "slipguard/graph/chunked_run.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/graph/solve_outputs.h"
#include "slipguard/graph/window_run.h"

#include <chrono>
#include <deque>
#include <iterator>
#include <optional>

namespace slipguard::graph {
namespace {
double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The solve covers the GNSS epochs inside the IMU's span (imu_session.h): the others are dropped
// and counted; no overlap at all is an error.
void keepEpochsInsideImuSpan(Session& session, const ImuSession& imu, const io::SolveConfig& config,
                             WarningLog& warnings) {
  std::vector<SessionEpoch> kept;
  for (auto& e : session.epochs) {
    if (e.time - imu.first() >= 0.0 && imu.last() - e.time >= 0.0) {
      kept.push_back(std::move(e));
    } else {
      warnings.warn(kWarnOutsideImuSpan, "GNSS epoch " + e.time.toString(1) + " is outside the IMU log's span " +
                                             imu.first().toString(1) + " to " + imu.last().toString(1) + ": not solved");
    }
  }
  if (kept.size() < 2)
    throw Error("the IMU log (" + imu.first().toString(1) + " to " + imu.last().toString(1) +
                    ") overlaps fewer than two GNSS epochs of the session",
                config.imu);
  session.epochs = std::move(kept);
}

// IMU sessions carry states through GNSS gaps (a tunnel): one at every missing epoch of the
// rover's interval, with no GNSS factor, tied to its neighbours by the IMU factors alone. They
// start halfway between the neighbours' SPP states; solution.pos reports them with Q = 7.
void insertImuBridgeEpochs(Session& session, double maxGapS) {
  std::vector<SessionEpoch> out;
  for (std::size_t k = 0; k < session.epochs.size(); ++k) {
    if (k > 0) {
      const SessionEpoch &a = session.epochs[k - 1], &b = session.epochs[k];
      const double gap = b.time - a.time;
      const int missing = static_cast<int>(std::lround(gap / session.interval)) - 1;
      if (missing > 0 && gap <= maxGapS) {
        for (int m = 1; m <= missing; ++m) {
          SessionEpoch e;
          e.time = a.time + m * session.interval;
          const double f = (e.time - a.time) / gap;
          e.sppPosition = a.sppPosition + f * (b.sppPosition - a.sppPosition);
          e.imuOnly = true;
          out.push_back(e);
        }
      }
    }
    out.push_back(std::move(session.epochs[k]));
  }
  session.epochs = std::move(out);
}
}  // namespace

void fitSessionToImu(Session& session, const ImuSession& imu, const io::SolveConfig& config, WarningLog& warnings) {
  keepEpochsInsideImuSpan(session, imu, config, warnings);
  insertImuBridgeEpochs(session, config.maxImuBridgeSeconds);
}

namespace {
// The session of `config` as one problem (a session no longer than one chunk: chunked_run.h).
SolveRunReport solveWhole(Session session, const std::optional<ImuSession>& imu, const io::SolveConfig& config,
                          WarningLog& warnings, const io::ProgressFn& progress,
                          std::chrono::steady_clock::time_point start) {
  SolveTimings timings;
  if (imu) fitSessionToImu(session, *imu, config, warnings);
  timings.readSeconds = since(start);

  auto t = std::chrono::steady_clock::now();
  SmootherOptions options = smootherOptions(config, session.interval);
  if (imu) options.problem.imu = &*imu;
  std::unique_ptr<SessionProblem> problemPtr;
  const SmootherResult result = runBatchSmoother(session, problemPtr, options, progress);
  timings.buildSeconds = result.buildSeconds;
  timings.solveSeconds = since(t) - result.buildSeconds;
  SessionProblem& problem = *problemPtr;
  if (!result.converged) warnings.warn("solve", "the solver did not converge in every stage (see summary.json)");
  if (!result.covarianceComputed)
    warnings.warn("solve", "the position covariance could not be computed: sigmas are 0 and no epoch is called fixed");
  timings.totalSeconds = since(start);
  writeSolveOutputs(problem, result, config, timings, warnings);

  SolveRunReport report;
  report.epochs = result.epochs.size();
  const EpochCounts counts = countEpochs(result.epochs);
  report.fixedEpochs = counts.fixed;
  report.floatEpochs = counts.floating;
  report.codeOnlyEpochs = counts.codeOnly;
  report.bridgedEpochs = counts.bridged;
  report.arcs = problem.arcs().size();
  report.ddAmbiguities = result.fixing.dds.size();
  for (const auto& dd : result.fixing.dds) report.fixedAmbiguities += dd.fixed.has_value();
  report.ratio = result.fixing.ratio;
  report.converged = result.converged;
  report.fixingReason = result.fixing.reason;
  report.totalSeconds = since(start);
  return report;
}
}  // namespace

SolveRunReport runSolve(const io::SolveConfig& config, WarningLog& warnings, const io::ProgressFn& progress) {
  if (config.mode == "window") return runWindowSolve(config, warnings);
  if (config.mode != "batch") throw Error("unknown mode '" + config.mode + "' (batch or window)", config.path);
  const auto start = std::chrono::steady_clock::now();
  // The epochs are read until they span more than one chunk (chunked_run.h): a shorter session
  // is solved whole, a longer one goes on chunk by chunk from what was read.
  SessionReader reader(config, warnings);
  std::deque<SessionEpoch> epochs;
  const bool ended = readFirstChunk(reader, config, epochs, progress);
  std::optional<ImuSession> imu;
  if (!config.imu.empty()) imu = readImuSession(config, warnings, progress);
  if (!ended) return runChunkedSolve(reader, std::move(epochs), imu ? &*imu : nullptr, config, warnings, progress);
  Session session = reader.finish();
  session.epochs.assign(std::make_move_iterator(epochs.begin()), std::make_move_iterator(epochs.end()));
  return solveWhole(std::move(session), imu, config, warnings, progress, start);
}

}  // namespace slipguard::graph
