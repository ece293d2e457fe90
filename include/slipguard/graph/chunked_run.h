#pragma once
// The chunked batch (issue 25): a batch session longer than one chunk (chunk_s; left out: 1800
// epochs of the rover's interval, 30 min at 1 Hz) is solved as overlapping
// chunks, each a full batch (slip stage, fixing, holds: batch_smoother.h) of its own, so the
// memory is set by the chunk, not the session.
//
// Chunks: chunk k starts at the first epoch at or after start(k-1) + chunk_s - overlap_s and
// holds the epochs before its start + chunk_s; the last takes whatever is left once that is at
// most half a stride (chunk_s - overlap_s) past a chunk's length, so the session's tail is never
// a sliver. A session no longer than wholeSessionLimit is solved whole (solve_run.cpp). The
// epochs come from one SessionReader, read once in time order (the pre-screens see the session
// as the whole batch does); kept are the chunk being solved and what was read past it (its
// overlap with the next chunk and the read-ahead that decides whether it is the last, half a
// stride).
//
// Agreement: where a chunk's arcs continue the previous chunk's (graph/chunk_arcs.h), the
// integer differences both fixed must be equal; where any differs, the two chunks' joined span
// is read again from the files (SessionReaderOptions from / to) and solved as one batch (twice
// a chunk's memory) that replaces both (a counted warning kWarnChunksDisagree, and
// summary.json's rejoined_chunks and the chunk's `joined`). A joined span is not joined again:
// a later disagreement is a counted warning and its chunk's integers are kept.
//
// Gaps: where no epoch lies in an overlap the chunks share no arc (kWarnChunkGap); where the gap
// is longer than a chunk, the empty chunks are skipped (kWarnChunkWithoutData) and the next
// chunk starts at the data.
//
// Stitching: each chunk writes the epochs from the middle of its overlap with the chunk before
// to the middle of its overlap with the one after (graph/chunked_outputs.h).
//
// The IMU (imu: in the config) is read and fused whole as for the batch (readImuSession: ~56
// bytes per sample, 40 MB for two hours at 100 Hz); each chunk's problem uses its span.
#include "slipguard/core/warnings.h"
#include "slipguard/graph/chunk_arcs.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/graph/session_observations.h"
#include "slipguard/graph/solve_run.h"
#include "slipguard/io/progress.h"
#include "slipguard/io/solve_config.h"

#include <deque>
#include <functional>
#include <vector>

namespace slipguard::graph {

inline constexpr const char* kWarnChunksDisagree = "chunk_integers_disagree";
inline constexpr const char* kWarnChunkGap = "chunk_overlap_without_data";
inline constexpr const char* kWarnChunkWithoutData = "chunk_without_data";

/// chunk_s left out: this many epochs of the rover's interval (graph memory grows with epochs).
inline constexpr int kChunkEpochs = 1800;
/// The rover's interval: the header's INTERVAL, else the shortest step among `epochs`, else 1 s.
double sessionInterval(const SessionReader& reader, const std::deque<SessionEpoch>& epochs);
/// `config` with chunk_s (0: kChunkEpochs x interval) and overlap_s (negative: a sixth of the
/// chunk) resolved; throws slipguard::Error (naming the config) for an overlap not shorter than
/// the chunk.
io::SolveConfig withChunkPlan(const io::SolveConfig& config, double interval);
/// Sessions spanning at most this are solved whole: chunk_s + (chunk_s - overlap_s) / 2 (of a
/// resolved config).
double wholeSessionLimit(const io::SolveConfig& config);

/// Reads `reader` into `epochs` until they span more than wholeSessionLimit (false) or the
/// session ends (true: solve it whole).
bool readFirstChunk(SessionReader& reader, const io::SolveConfig& config, std::deque<SessionEpoch>& epochs,
                    const io::ProgressFn& progress = {});

/// Test hook: sees (and may change) each chunk's pieces after they are matched to the previous
/// chunk's and before they are compared (a test forces a disagreement to show the joined solve).
struct ChunkedRunHooks {
  std::function<void(int chunk, std::vector<ArcPiece>& pieces)> afterMatching;
};

/// Solves the session of `reader` chunk by chunk and writes the stitched outputs; `epochs` are
/// those read so far (in time order; they span more than wholeSessionLimit). `imu`: the fused IMU
/// of an IMU session, else null.
SolveRunReport runChunkedSolve(SessionReader& reader, std::deque<SessionEpoch> epochs, const ImuSession* imu,
                               const io::SolveConfig& config, WarningLog& warnings, const io::ProgressFn& progress,
                               const ChunkedRunHooks& hooks = {});

}  // namespace slipguard::graph
