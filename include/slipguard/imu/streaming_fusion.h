#pragma once
// StreamingClusterFusion: the ClusterFusion of a log fed a row at a time (the sliding window's
// IMU, read as the GNSS epochs advance), in memory that does not grow with the log.
//
// What the whole-log fusion measures over the whole log comes here from a leading stretch, the
// first `leadingS` seconds (a receiver cannot see the future): the IMUs fused (those with samples
// in it), their noise weights and centroid, and the consistency test's noise. These stay fixed.
// The stretch is fused whole (ClusterFusion::fuse) to measure them and kept (leading()): its
// static part gives the noise model where no imu_noise file is given (graph/imu_stream.h).
//
// Then the epochs are fused a block of `chunkS` at a time. Each block is resampled and tested
// with contextBefore() epochs before it and contextAfter() after it, so that each of its epochs
// is excluded or kept exactly as in one pass over the whole log (the test's trailing window, its
// onset dated back one window, its hold after a failure, the rate derivative's neighbours, the
// stuck-run length all reach no further); the combination carries its relative biases
// (FusionState) from block to block. With the parameters of the same stretch the output equals
// the whole-log fusion's (tests/imu/test_streaming_fusion.cpp). An epoch is settled once the
// rows contextAfter() epochs (and one dropout bracket) beyond it are in: 0.3 s at 100 Hz.
//
// Warnings as the whole-log fusion gives them, each once: a gap or a stuck run of one IMU as
// its rows show it, a fault or disagreement by the block its test fired in.
#include "slipguard/core/warnings.h"
#include "slipguard/imu/cluster_fusion.h"

#include <deque>
#include <map>
#include <optional>
#include <vector>

namespace slipguard::imu {

struct StreamingFusionOptions {
  FusionOptions fusion;
  double leadingS = 60.0;  // the stretch the fixed parameters are measured on
  double chunkS = 2.0;     // epochs fused per block
};

class StreamingClusterFusion {
 public:
  StreamingClusterFusion(ClusterDescription cluster, StreamingFusionOptions options, std::string logPath = "");

  /// One row of the log (time ordered, as ImuLogReader gives them).
  void push(const ImuSample& row, WarningLog& warnings);
  /// The log ended: what is left can be fused.
  void finish(WarningLog& warnings);
  /// Appends the fused epochs (valid ones, imu = 0, SI) that the rows so far settle.
  void fuseSettled(std::vector<ImuSample>& out, WarningLog& warnings);

  /// The leading stretch has been fused (parameters known).
  bool started() const { return lead_.has_value(); }
  /// The leading stretch's whole-log fusion: weights, centroid, noise, test noise, its epochs.
  const FusionResult& leading() const { return *lead_; }
  bool finished() const { return finished_; }
  /// Every fused epoch has been handed out (after finish()).
  bool drained() const { return finished_ && lead_ && next_ >= total_; }
  std::size_t faults() const { return faults_; }

  std::size_t contextBefore() const;
  std::size_t contextAfter() const;

 private:
  struct ImuTail {
    std::deque<BoardSample> samples;  // the raw samples the next blocks need
    std::optional<GpsTime> first, last;
    long stuckRun = 0;                // identical samples so far, ending at `last`
    BoardSample stuckStart;
  };
  void observe(int id, const BoardSample& b, WarningLog& warnings);
  void closeStuckRun(int id, ImuTail& t, WarningLog& warnings);
  void startFromLeadingStretch(WarningLog& warnings);
  void fuseBlock(std::size_t to, std::vector<ImuSample>& out, WarningLog& warnings);
  GpsTime epochTime(std::size_t k) const;
  bool wanted(int id) const;

  ClusterDescription cluster_;
  StreamingFusionOptions options_;
  ClusterFusion fusion_;
  std::string path_;
  std::map<int, std::vector<BoardSample>> leadRows_;  // until the leading stretch is fused
  std::optional<GpsTime> firstRow_, lastRow_;
  std::optional<FusionResult> lead_;
  std::map<int, ImuTail> tails_;
  std::map<int, bool> unknownWarned_;
  FusionState state_;
  std::size_t next_ = 0;      // the first epoch not yet fused
  std::size_t total_ = 0;     // epochs of the log (known once finished)
  Eigen::Vector3d previousGyro_ = Eigen::Vector3d::Zero();
  std::uint8_t previousValid_ = 0;
  std::size_t faults_ = 0;
  bool finished_ = false;
};

}  // namespace slipguard::imu
