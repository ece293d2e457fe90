#pragma once
// The outputs of a chunked batch (graph/chunked_run.h), stitched: each chunk contributes the
// epochs of its written span [from, to) (the overlaps' middles) to solution.pos, states.csv,
// residuals.csv and slips.csv, with its arcs renumbered to session-wide ids (graph/chunk_arcs.h);
// ambiguities.csv has one row per session arc, its DD (in the session-wide meaning of
// io/ambiguity_scoring.h) from the chunk that wrote most of its epochs; summary.json the session
// totals and a `chunks` list. Every file goes through io::AtomicFile, committed only in finish().
#include "slipguard/core/warnings.h"
#include "slipguard/graph/batch_smoother.h"
#include "slipguard/graph/chunk_arcs.h"
#include "slipguard/graph/session_observations.h"
#include "slipguard/io/atomic_file.h"
#include "slipguard/io/json_writer.h"
#include "slipguard/io/solve_config.h"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace slipguard::graph {

/// What summary.json's `chunks` list says of one chunk.
struct ChunkRecord {
  int index = 0;
  GpsTime first, last;              // its epochs
  std::optional<GpsTime> from, to;  // its written span (none: the session's start / end)
  std::size_t epochs = 0, writtenEpochs = 0, fixedEpochs = 0, arcs = 0, sharedArcs = 0;
  std::size_t comparedIntegers = 0, disagreeingIntegers = 0;  // with the chunk before
  bool joined = false;  // the joined span of two chunks solved again (they disagreed)
  double seconds = 0;
  std::string fixingReason;
  bool converged = true, covarianceComputed = true;
  double ratio = 0;
};

/// One chunk's rows of its written span, held until the next chunk agrees with it.
struct ChunkText {
  std::string pos, states, residuals, slips;
  std::vector<ArcPiece> pieces;          // matched (session arcs and offsets set)
  std::vector<std::size_t> writtenEpochs;  // per piece: its epochs inside the written span
  EpochCounts counts;  // of the written epochs
  std::size_t epochs = 0;
  std::map<std::string, std::size_t> factors, slipStatus;
  std::size_t slipDecisions = 0;
  ChunkRecord record;
};

/// The rows of `problem` / `result` whose time lies in [from, to).
ChunkText chunkTextOf(const SessionProblem& problem, const SmootherResult& result, std::vector<ArcPiece> pieces,
                      const std::optional<GpsTime>& from, const std::optional<GpsTime>& to);

class ChunkedOutputs {
 public:
  /// Opens the six files in config.outputDir (their temporaries) and writes their headers
  /// (`session`: the reader's, for the .pos point).
  ChunkedOutputs(const io::SolveConfig& config, const Session& session, bool imu);
  /// Appends a chunk's rows.
  void commit(ChunkText chunk);
  /// ambiguities.csv and summary.json, then every file renamed onto its name. `session` is the
  /// reader's (its counts), `extra` more summary keys (timings, chunking).
  void finish(const Session& session, const WarningLog& warnings, const io::JsonObject& timings,
              std::size_t rejoins);

  /// After finish(): the session's totals.
  std::size_t epochs() const { return epochs_; }
  EpochCounts counts() const { return counts_; }
  std::size_t sessionArcs() const { return writtenArcs_; }
  std::size_t ddAmbiguities() const { return dds_; }
  std::size_t fixedAmbiguities() const { return fixedDds_; }
  const std::vector<ChunkRecord>& chunks() const { return chunks_; }

 private:
  struct SessionArcRow {
    gnss::SatId sat;
    std::string code, baseCode, start;
    GpsTime first, last;
    std::size_t epochs = 0, mainEpochs = 0;
    bool hasMain = false, fdma = false;
    int ref = -1;
    std::optional<double> floatDd, sigma;
    std::optional<long long> fixedDd;
  };
  const io::SolveConfig& config_;
  bool imu_;
  std::unique_ptr<io::AtomicFile> pos_, states_, residuals_, ambiguities_, slips_, summary_;
  std::map<int, SessionArcRow> rows_;
  std::size_t epochs_ = 0;
  EpochCounts counts_;
  std::map<std::string, std::size_t> factors_, slipStatus_, arcStarts_;
  std::size_t slipDecisions_ = 0, writtenArcs_ = 0, dds_ = 0, fixedDds_ = 0;
  std::vector<ChunkRecord> chunks_;
};

}  // namespace slipguard::graph
