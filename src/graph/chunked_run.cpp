#include "slipguard/graph/chunked_run.h"

#include "slipguard/core/error.h"
#include "slipguard/graph/chunk_arcs.h"
#include "slipguard/graph/chunked_outputs.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

namespace slipguard::graph {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// One chunk's batch: the session it solved (the problem refers to it), the problem, the result.
struct SolvedSpan {
  std::unique_ptr<Session> session;
  std::unique_ptr<SessionProblem> problem;
  SmootherResult result;
  double seconds = 0;
};

// The solved chunk whose rows wait for the next chunk's agreement.
struct PendingChunk {
  ChunkText text;
  GpsTime start, last;
  int sessionArcsBefore = 0;  // the session-arc counter before its pieces were matched
  bool joined = false;
};

class ChunkedBatch {
 public:
  ChunkedBatch(SessionReader& reader, std::deque<SessionEpoch> epochs, const ImuSession* imu,
               const io::SolveConfig& config, double interval, WarningLog& warnings, const io::ProgressFn& progress,
               const ChunkedRunHooks& hooks)
      : reader_(reader), raw_(std::move(epochs)), imu_(imu), config_(withChunkPlan(config, interval)),
        warnings_(warnings), progress_(progress), hooks_(hooks),
        stride_(config_.chunkSeconds - config_.overlapSeconds), interval_(interval), outputs_(config_, reader.session(), imu != nullptr) {
    // An IMU session solves only the epochs inside the IMU's span (as fitSessionToImu does for
    // the whole batch): those outside are dropped as they are read, with the same warning.
    std::deque<SessionEpoch> inside;
    for (auto& e : raw_)
      if (insideImuSpan(e)) inside.push_back(std::move(e));
    raw_ = std::move(inside);
  }

  SolveRunReport run();

 private:
  void readUntil(const GpsTime& t);
  bool insideImuSpan(const SessionEpoch& e);
  SolvedSpan solve(std::unique_ptr<Session> session);
  // The chunk ending at `last`, out of raw_ (what the next chunk, from `next`, needs stays there).
  std::unique_ptr<Session> takeChunk(const GpsTime& last, const std::optional<GpsTime>& next);
  // [from, to] read again from the files (a joined solve: the chunks' epochs were given away).
  std::unique_ptr<Session> readSpan(const GpsTime& from, const GpsTime& to);
  std::optional<GpsTime> nextStart(const GpsTime& start, const GpsTime& last);

  SessionReader& reader_;
  std::deque<SessionEpoch> raw_;  // epochs read, from the next chunk's start on
  bool ended_ = false;
  const ImuSession* imu_;
  const io::SolveConfig config_;  // chunk_s and overlap_s resolved (withChunkPlan)
  WarningLog& warnings_;
  io::ProgressFn progress_;
  ChunkedRunHooks hooks_;
  double stride_, interval_ = 1.0;
  ChunkedOutputs outputs_;
  double solveSeconds_ = 0;
  std::size_t rejoins_ = 0;
};

void ChunkedBatch::readUntil(const GpsTime& t) {
  SessionEpoch epoch;
  while (!ended_ && (raw_.empty() || raw_.back().time - t < 0.0)) {
    if (!reader_.next(epoch)) {
      ended_ = true;
      break;
    }
    if (progress_) progress_("epochs", reader_.pairsRead(), 0);
    if (insideImuSpan(epoch)) raw_.push_back(std::move(epoch));
  }
}

bool ChunkedBatch::insideImuSpan(const SessionEpoch& e) {
  if (!imu_ || (e.time - imu_->first() >= 0.0 && imu_->last() - e.time >= 0.0)) return true;
  warnings_.warn(kWarnOutsideImuSpan, "GNSS epoch " + e.time.toString(1) + " is outside the IMU log's span " +
                                          imu_->first().toString(1) + " to " + imu_->last().toString(1) + ": not solved");
  return false;
}

SolvedSpan ChunkedBatch::solve(std::unique_ptr<Session> session) {
  const auto start = Clock::now();
  SolvedSpan s;
  s.session = std::move(session);
  s.session->interval = interval_;
  const GpsTime from = s.session->epochs.front().time, to = s.session->epochs.back().time;
  if (imu_) fitSessionToImu(*s.session, *imu_, config_, warnings_);
  SmootherOptions options = smootherOptions(config_, interval_);
  if (imu_) options.problem.imu = imu_;
  s.result = runBatchSmoother(*s.session, s.problem, options, progress_);
  if (!s.result.converged)
    warnings_.warn("solve", "the chunk " + from.toString(1) + " to " + to.toString(1) +
                                " did not converge in every stage (see summary.json)");
  if (!s.result.covarianceComputed)
    warnings_.warn("solve", "the chunk " + from.toString(1) + " to " + to.toString(1) +
                                ": the position covariance could not be computed, no epoch in it is called fixed");
  s.seconds = since(start);
  solveSeconds_ += s.seconds;
  return s;
}

std::unique_ptr<Session> ChunkedBatch::takeChunk(const GpsTime& last, const std::optional<GpsTime>& next) {
  auto session = std::make_unique<Session>(reader_.session());
  // The epochs before the next chunk's start are its alone (moved); the overlap is copied.
  while (!raw_.empty() && raw_.front().time - last <= 0.0) {
    if (next && raw_.front().time - *next >= 0.0) break;
    session->epochs.push_back(std::move(raw_.front()));
    raw_.pop_front();
  }
  for (const auto& e : raw_)
    if (e.time - last <= 0.0) session->epochs.push_back(e);
  return session;
}

std::unique_ptr<Session> ChunkedBatch::readSpan(const GpsTime& from, const GpsTime& to) {
  SessionReaderOptions options;
  options.from = from;
  options.to = to;
  WarningLog quiet;  // its warnings were counted when the span was first read
  quiet.setSink(nullptr);
  SessionReader reader(config_, quiet, options);
  auto session = std::make_unique<Session>(reader_.session());
  SessionEpoch epoch;
  while (reader.next(epoch)) session->epochs.push_back(std::move(epoch));
  if (session->epochs.empty()) throw Error("no epoch between " + from.toString(1) + " and " + to.toString(1) + " when read again", config_.rover);
  return session;
}

// The next chunk's start: the first epoch at or after start + stride. Where the data leave a gap
// the chunks do not overlap (warned), and chunks with no epoch at all are skipped (warned).
std::optional<GpsTime> ChunkedBatch::nextStart(const GpsTime& start, const GpsTime& last) {
  const GpsTime nominal = start + stride_;
  for (const auto& e : raw_) {
    if (e.time - nominal < 0.0) continue;
    if (e.time - last > 0.0) {
      const double gap = e.time - last;
      const int empty = static_cast<int>(std::floor((e.time - nominal) / stride_));
      if (empty >= 1)
        warnings_.warn(kWarnChunkWithoutData, "no epoch from " + last.toString(1) + " to " + e.time.toString(1) + " (" +
                                                  std::to_string(gap) + " s): " + std::to_string(empty) +
                                                  " chunk(s) without data skipped; the next starts at the data");
      else
        warnings_.warn(kWarnChunkGap, "no epoch from " + last.toString(1) + " to " + e.time.toString(1) +
                                          ": the chunks before and after share no overlap, their integers are not compared");
    }
    return e.time;
  }
  return std::nullopt;
}

SolveRunReport ChunkedBatch::run() {
  const auto start = Clock::now();
  const double tail = config_.chunkSeconds + 0.5 * stride_;
  while (raw_.size() < 2 && !ended_)  // an IMU session: its first epochs inside the IMU's span
    readUntil(raw_.empty() ? GpsTime{} : raw_.back().time + 1e-6);
  if (raw_.size() < 2)
    throw Error("the IMU log overlaps fewer than two GNSS epochs of the session", config_.imu);
  GpsTime chunkStart = raw_.front().time;
  std::vector<ArcPiece> committed;  // the last committed chunk's pieces
  std::optional<PendingChunk> pending;
  std::optional<GpsTime> writtenFrom;
  int sessionArcs = 0, index = 0;
  for (;;) {
    readUntil(chunkStart + tail);
    const bool last = ended_ && raw_.back().time - chunkStart <= tail;
    GpsTime chunkLast = chunkStart;
    for (const auto& e : raw_)
      if (e.time - chunkStart >= 0.0 && (last || e.time - (chunkStart + config_.chunkSeconds) < 0.0)) chunkLast = e.time;
    const std::optional<GpsTime> next = last ? std::nullopt : nextStart(chunkStart, chunkLast);
    // Written up to the middle of the overlap with the next chunk (its start where they do not overlap).
    std::optional<GpsTime> to;
    if (next) to = chunkLast - *next > 0.0 ? *next + 0.5 * (chunkLast - *next) : *next;

    SolvedSpan span = solve(takeChunk(chunkLast, next));
    std::vector<ArcPiece> pieces = arcPiecesOf(*span.problem, span.result);
    const int arcsBefore = sessionArcs;
    matchPieces(pending ? pending->text.pieces : std::vector<ArcPiece>{}, pieces, sessionArcs);
    if (hooks_.afterMatching) hooks_.afterMatching(index, pieces);
    ChunkAgreement agreement;
    if (pending) agreement = compareIntegers(pending->text.pieces, pieces);

    if (pending && agreement.disagreeing > 0 && !pending->joined) {
      std::string what = std::to_string(agreement.disagreeing) + " of " + std::to_string(agreement.compared) +
                         " integer differences of the arcs they share differ";
      for (const auto& e : agreement.examples) what += "; " + e;
      warnings_.warn(kWarnChunksDisagree, "the chunks starting " + pending->start.toString(1) + " and " +
                                              chunkStart.toString(1) + " disagree (" + what +
                                              "): their joined span is solved again as one");
      span = SolvedSpan{};  // free the chunk before the joined solve
      pieces.clear();
      sessionArcs = pending->sessionArcsBefore;
      SolvedSpan joined = solve(readSpan(pending->start, chunkLast));
      std::vector<ArcPiece> joinedPieces = arcPiecesOf(*joined.problem, joined.result);
      matchPieces(committed, joinedPieces, sessionArcs);
      const ChunkAgreement withCommitted = compareIntegers(committed, joinedPieces);
      ChunkRecord record = pending->text.record;
      const int pendingIndex = record.index;
      const GpsTime pendingStart = pending->start;
      const int arcsBeforePending = pending->sessionArcsBefore;
      pending.emplace();
      pending->text = chunkTextOf(*joined.problem, joined.result, std::move(joinedPieces), writtenFrom, to);
      pending->text.record.index = pendingIndex;
      pending->text.record.joined = true;
      pending->text.record.sharedArcs = withCommitted.shared;
      pending->text.record.comparedIntegers = withCommitted.compared;
      pending->text.record.disagreeingIntegers = withCommitted.disagreeing;
      pending->text.record.seconds = joined.seconds;
      pending->start = pendingStart;
      pending->last = chunkLast;
      pending->sessionArcsBefore = arcsBeforePending;
      pending->joined = true;
      ++rejoins_;
    } else {
      if (pending && agreement.disagreeing > 0)
        warnings_.warn(kWarnChunksDisagree,
                       "the chunk starting " + chunkStart.toString(1) + " disagrees with the joined span before it (" +
                           std::to_string(agreement.disagreeing) + " of " + std::to_string(agreement.compared) +
                           " integer differences): kept as solved (a joined span is not joined again)");
      const std::optional<GpsTime> from = pending ? pending->text.record.to : writtenFrom;
      ChunkText text = chunkTextOf(*span.problem, span.result, std::move(pieces), from, to);
      text.record.index = index;
      text.record.sharedArcs = agreement.shared;
      text.record.comparedIntegers = agreement.compared;
      text.record.disagreeingIntegers = agreement.disagreeing;
      text.record.seconds = span.seconds;
      span = SolvedSpan{};
      if (pending) {
        committed = pending->text.pieces;
        writtenFrom = pending->text.record.to;
        outputs_.commit(std::move(pending->text));
      }
      pending.emplace();
      pending->text = std::move(text);
      pending->start = chunkStart;
      pending->last = chunkLast;
      pending->sessionArcsBefore = arcsBefore;
    }
    if (last) break;
    chunkStart = *next;
    ++index;
  }
  outputs_.commit(std::move(pending->text));
  const Session& session = reader_.finish();
  io::JsonObject timings;
  timings.add("solve_s", solveSeconds_).add("total_s", since(start));
  outputs_.finish(session, warnings_, timings, rejoins_);

  SolveRunReport report;
  report.epochs = outputs_.epochs();
  const EpochCounts counts = outputs_.counts();
  report.fixedEpochs = counts.fixed;
  report.floatEpochs = counts.floating;
  report.codeOnlyEpochs = counts.codeOnly;
  report.bridgedEpochs = counts.bridged;
  report.arcs = outputs_.sessionArcs();
  report.ddAmbiguities = outputs_.ddAmbiguities();
  report.fixedAmbiguities = outputs_.fixedAmbiguities();
  report.converged = true;
  report.ratio = 1e300;
  for (const auto& c : outputs_.chunks()) {
    report.converged = report.converged && c.converged;
    report.ratio = std::min(report.ratio, c.ratio);
    if (report.fixingReason.empty()) report.fixingReason = c.fixingReason;
  }
  report.totalSeconds = since(start);
  return report;
}

}  // namespace

double sessionInterval(const SessionReader& reader, const std::deque<SessionEpoch>& epochs) {
  if (reader.session().interval > 0) return reader.session().interval;
  double step = 1e9;  // no INTERVAL in the header: the shortest step read (as SessionReader::finish)
  for (std::size_t k = 1; k < epochs.size(); ++k) step = std::min(step, epochs[k].time - epochs[k - 1].time);
  return step < 1e9 && step > 0 ? step : 1.0;
}

io::SolveConfig withChunkPlan(const io::SolveConfig& config, double interval) {
  io::SolveConfig c = config;
  if (!(c.chunkSeconds > 0)) c.chunkSeconds = kChunkEpochs * interval;
  if (c.overlapSeconds < 0) c.overlapSeconds = c.chunkSeconds / 6.0;
  if (!(c.overlapSeconds < c.chunkSeconds))
    throw Error("'overlap_s' (" + std::to_string(c.overlapSeconds) + " s) must be shorter than the chunk (" +
                    std::to_string(c.chunkSeconds) + " s: " + std::to_string(kChunkEpochs) + " epochs of " +
                    std::to_string(interval) + " s, or give chunk_s)",
                config.path);
  return c;
}

double wholeSessionLimit(const io::SolveConfig& config) {
  return config.chunkSeconds + 0.5 * (config.chunkSeconds - config.overlapSeconds);
}

bool readFirstChunk(SessionReader& reader, const io::SolveConfig& config, std::deque<SessionEpoch>& epochs,
                    const io::ProgressFn& progress) {
  SessionEpoch epoch;
  std::optional<double> limit;  // known from the second epoch on (the interval)
  while (!limit || epochs.back().time - epochs.front().time <= *limit) {
    if (!reader.next(epoch)) return true;
    if (progress) progress("epochs", reader.pairsRead(), 0);
    epochs.push_back(std::move(epoch));
    if (!limit && epochs.size() >= 2) limit = wholeSessionLimit(withChunkPlan(config, sessionInterval(reader, epochs)));
  }
  return false;
}

SolveRunReport runChunkedSolve(SessionReader& reader, std::deque<SessionEpoch> epochs, const ImuSession* imu,
                               const io::SolveConfig& config, WarningLog& warnings, const io::ProgressFn& progress,
                               const ChunkedRunHooks& hooks) {
  if (epochs.empty()) throw Error("no epoch to solve", config.rover);
  const double interval = sessionInterval(reader, epochs);
  ChunkedBatch batch(reader, std::move(epochs), imu, config, interval, warnings, progress, hooks);
  return batch.run();
}

}  // namespace slipguard::graph
