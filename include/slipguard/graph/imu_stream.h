#pragma once
// ImuStream: the sliding window's IMU, read and fused incrementally (issue 11: memory that does
// not grow with the session). The log is read a few seconds at a time as the GNSS epochs advance
// (advanceTo), fused block by block (imu/streaming_fusion.h), and only the fused samples the
// window still needs are kept (release): from its oldest state, less a margin, to just past the
// newest GNSS epoch. session() is the ImuSession the window's factors read, `windowed`: a look-up
// outside what is kept is an internal error, never a quiet extrapolation.
//
// What the batch measures over the whole log comes from the log's first `leadingS` seconds (a
// receiver in real time has only those; the scenarios start with 30 s standing still): the IMUs
// fused, their weights, the centroid and lever arm, the fault test's noise, and (without
// imu_noise) the noise model, from the Allan analysis of the longest static stretch in it. The
// stream is ready once the stretch is read: the first answer waits for it (a real-time receiver
// waits for its IMU noise calibration the same way).
//
// An epoch's fused samples are settled 0.3 s of rows after it (streaming_fusion.h): in real time
// the head answer would wait that long for its IMU.
//
// Span: first() is known at once; the end only when the log ends (ended(), last()). Gaps as in
// readImuSession with keepGaps: warned, counted, an entry of session().gaps while kept.
#include "slipguard/core/warnings.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/imu/imu_log.h"
#include "slipguard/imu/streaming_fusion.h"
#include "slipguard/io/solve_config.h"

#include <memory>
#include <optional>
#include <vector>

namespace slipguard::graph {

struct ImuStreamOptions {
  double leadingS = 60.0;    // the stretch the weights and the noise model come from
  double chunkS = 2.0;       // fused per block
  double marginS = 1.0;      // kept before the oldest time still needed
  double maxBridgedGapS = 0.5;
};

class ImuStream {
 public:
  /// Opens the log and reads its leading stretch; throws slipguard::Error (naming the file) as
  /// readImuSession does.
  ImuStream(const io::SolveConfig& config, WarningLog& warnings, const ImuStreamOptions& options = {});

  const ImuSession& session() const { return session_; }
  /// Reads and fuses until a sample after t is kept, or the log has ended.
  void advanceTo(const GpsTime& t);
  /// The window needs nothing before t any more (less marginS).
  void release(const GpsTime& t);

  GpsTime first() const { return first_; }
  bool ended() const { return ended_; }
  /// The span's end; only once ended().
  GpsTime last() const;
  /// t lies in the span (after advanceTo(t)).
  bool inside(const GpsTime& t) const { return t - first_ >= 0.0 && (!ended_ || last() - t >= 0.0); }
  std::size_t gaps() const { return gapCount_; }
  std::size_t keptSamples() const { return session_.samples.size(); }

 private:
  bool readChunk();  // false once the log has ended
  void take(const std::vector<imu::ImuSample>& fused);
  void dropBefore(const GpsTime& t);

  io::SolveConfig config_;
  WarningLog& warnings_;
  ImuStreamOptions options_;
  imu::ClusterDescription cluster_;
  std::unique_ptr<imu::ImuLogReader> reader_;
  std::unique_ptr<imu::StreamingClusterFusion> fusion_;
  ImuSession session_;
  ImuSessionOptions sessionOptions_;
  std::optional<GpsTime> lastFused_;
  std::vector<imu::ImuSample> fused_;
  GpsTime first_;
  std::size_t gapCount_ = 0, taken_ = 0;
  bool ended_ = false;
  bool released_ = false;  // the window has said what it needs
};

}  // namespace slipguard::graph
