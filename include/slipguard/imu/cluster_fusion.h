#pragma once
// ClusterFusion: N calibrated IMUs -> one virtual IMU at the array centroid (DESIGN.md step 1).
//   1. every IMU resampled onto the cluster epochs (epoch_series.h), stuck runs found;
//   2. each IMU's white noise estimated from the array itself (noise_estimation.h), giving
//      weights w_i = 1 / mean-axis variance (gyro and accel apart);
//   3. faulty IMUs found and excluded while faulty (consistency_test.h);
//   4. combined at the accel-weighted centroid p_c = sum w_i p_i / sum w_i. A rigid board has
//      a_i = a_c + wdot x r_i + w x (w x r_i), r_i = p_i - p_c, so sum w_i a_i / sum w_i = a_c
//      exactly: the lever-arm terms cancel. Each accelerometer is moved to p_c first,
//      a_i' = a_i - wdot x r_i - w x (w x r_i) (w the fused gyro, wdot its central difference):
//      with all IMUs in, sum w_i a_i' = sum w_i a_i (the terms cancel, noise of wdot included);
//      with one out, the mean of the others is still at p_c. Gyros need no lever arm.
//      An IMU that is out is stood in for by the others plus its relative bias (a running mean,
//      relativeBiasS, of its difference from the others while it was in), so that excluding an
//      IMU does not step the output by its calibration residual times its weight.
// N = 1 passes the IMU through (the single-IMU baseline); N = 2 fuses without fault isolation.
#include "slipguard/core/time.h"
#include "slipguard/core/warnings.h"
#include "slipguard/imu/board_samples.h"
#include "slipguard/imu/cluster_description.h"
#include "slipguard/imu/consistency_test.h"
#include "slipguard/imu/epoch_series.h"
#include "slipguard/imu/noise_estimation.h"

#include <Eigen/Core>

#include <map>
#include <vector>

namespace slipguard::imu {

inline constexpr const char* kWarnNoImuAtEpoch = "fusion_no_imu_at_epoch";

struct FusionOptions {
  std::vector<int> select;     // IMU ids to fuse; empty = all in the cluster description
  double maxGapFactor = 2.5;   // an IMU gap wider than this many sample intervals is a dropout
  int stuckMinRun = 5;         // identical consecutive raw samples that make a stuck run
  bool faultDetection = true;
  double relativeBiasS = 10.0;  // running-mean length of each IMU's relative bias
  ConsistencyOptions consistency;
};

struct FusionResult {
  std::vector<GpsTime> epochs;
  std::vector<Eigen::Vector3d> gyro, accel;  // virtual IMU, board frame, SI
  std::vector<std::uint8_t> valid;           // false where no IMU was usable (not written)
  std::vector<int> usedCount;
  Eigen::Vector3d positionM = Eigen::Vector3d::Zero();
  std::vector<int> imuIds;
  std::map<int, double> gyroWeight, accelWeight;  // normalised to sum 1
  std::map<int, ImuNoiseEstimate> noise;
  std::map<int, EpochSeries> perImu;              // the resampled inputs
  std::map<int, std::vector<std::uint8_t>> excluded;
  std::vector<FaultInterval> faults;
  ConsistencyOptions consistency;     // as the test ran (widened without calibration)
  ConsistencyNoise consistencyNoise;  // the test's noise per IMU
};

/// What the combination carries from one block of epochs to the next (streaming_fusion.h):
/// each IMU's relative bias (running mean) and whether the last epoch had no IMU.
struct FusionState {
  struct RelativeBias {
    std::vector<Eigen::Vector3d> bias;
    std::vector<long> count;
    bool inGap = false;
  };
  RelativeBias gyro, accel;
  std::size_t firstEpoch = 0;  // the record's index of the block's epoch 0 (for messages)
};

class ClusterFusion {
 public:
  ClusterFusion(ClusterDescription cluster, FusionOptions options);

  /// Fuses board-frame samples (toBoardFrame of the log); throws if no selected IMU has data.
  FusionResult fuse(const std::map<int, std::vector<BoardSample>>& samples, WarningLog& warnings) const;

  /// Reads the log, converts it with the cluster description and fuses it.
  FusionResult fuseLog(const ImuLog& log, WarningLog& warnings) const;

  // The steps fuse() runs in turn, for the streaming fusion (streaming_fusion.h).
  /// The selected IMUs that have samples (throws or warns for the others as fuse()).
  std::map<int, std::vector<BoardSample>> chooseImus(const std::map<int, std::vector<BoardSample>>& samples,
                                                     WarningLog& warnings) const;
  /// Step 2 and the consistency test's noise, from r.perImu (r.imuIds set).
  void estimateParameters(FusionResult& r) const;
  /// Steps 3 and 4 over epochs [from, to) of r, whose epochs, perImu and parameters are set (and,
  /// for from > 0, gyro and valid at from - 1); the test sees all of r's epochs.
  void fuseEpochs(FusionResult& r, std::size_t from, std::size_t to, FusionState& state, WarningLog& warnings) const;

 private:
  void combine(FusionResult& r, const std::map<int, std::vector<Eigen::Vector3d>>& x,
               const std::map<int, double>& weight, std::size_t from, std::size_t to,
               std::vector<Eigen::Vector3d>& out, FusionState::RelativeBias& state, WarningLog& warnings) const;

  ClusterDescription cluster_;
  FusionOptions options_;
};

/// The virtual IMU as IMU-log rows (imu = 0, SI), valid epochs only.
std::vector<ImuSample> fusedSamples(const FusionResult& result);

}  // namespace slipguard::imu
