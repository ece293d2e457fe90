#pragma once
// Fault detection and exclusion for the IMU array.
// Per epoch k and IMU i among the usable IMUs S_k (available, not stuck, not saturated), with
// |S_k| >= 3, the residual against the median of the others:
//   gyro   d_i = w_i - median_{j in S_k, j != i} w_j
//   accel  d_i = a_i' - median a_j',  a' = a - wdot x r - w x (w x r)  (moved to the centroid)
// is averaged over a trailing window of L epochs (D_i) and tested per axis against
//   |D_i| > k_sigma * sigma_d,i / sqrt(L) + relative * |median signal| + floor
// (sigma_d from robust first differences of d_i; the relative term covers uncalibrated scale
// factor differences). Without calibration files the median of d_i over the log (the relative
// bias) is removed first, so only changes are tested, and ClusterFusion widens the relative
// terms tenfold (uncalibrated scale/misalignment differences of a few percent). A failing IMU is excluded from the epoch
// the failing window began (the onset: the window that first fails contains it) until `holdS`
// after the test last failed. Stuck and saturated samples are excluded where they are.
// With |S_k| = 2 a disagreement is detected but cannot be assigned: both stay in, counted.
// Where half or more of the tested IMUs fail at once it is the array model that is off (lever
// arms, scale factors under violent motion), not one IMU: none is excluded there, counted.
#include "slipguard/core/warnings.h"
#include "slipguard/imu/epoch_series.h"
#include "slipguard/imu/noise_estimation.h"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace slipguard::imu {

inline constexpr const char* kWarnFaultExcluded = "imu_fault_excluded";
inline constexpr const char* kWarnUnassignedDisagreement = "imu_disagreement_unassigned";
inline constexpr const char* kWarnArrayDisagreement = "imu_array_disagreement";

struct ConsistencyOptions {
  double windowS = 0.2;
  double kSigma = 6.0;
  double gyroRelative = 0.005, accelRelative = 0.005;  // of |signal|
  double gyroFloorRps = 0.002, accelFloorMps2 = 0.02;
  double holdS = 0.5;
  bool removeRelativeBias = false;
  int stuckMinRun = 5;  // a stuck run is known only after this many identical samples
};

/// One stretch of epochs where an IMU was excluded.
struct FaultInterval {
  int imu = 0;
  std::string kind;            // "inconsistent", "stuck", "saturated"
  std::size_t onset = 0;       // first excluded epoch
  std::size_t detected = 0;    // epoch at which the (causal) test first fired
  std::size_t end = 0;         // last excluded epoch (inclusive)
  double peakRatio = 0.0;      // largest |D| / threshold seen
};

struct ConsistencyResult {
  std::map<int, std::vector<std::uint8_t>> excluded;  // per IMU, per epoch
  std::vector<FaultInterval> faults;
};

/// What the test's thresholds are scaled by, per IMU and channel (gyro xyz, accel xyz): the
/// residual's noise sigma_d and (removeRelativeBias) its constant offset, the median of d.
struct ConsistencyNoise {
  std::map<int, Eigen::Matrix<double, 6, 1>> sigma, offset;
};

/// Where a block of a longer record sits (the streaming fusion tests it a block at a time):
/// epoch 0 of the series is epoch `firstEpoch` of the record (for the messages), and only the
/// runs (faults, disagreements) that start in [reportFrom, reportTo) are warned about and
/// listed: the others belong to the blocks before and after.
struct ConsistencyBlock {
  std::size_t firstEpoch = 0;
  std::size_t reportFrom = 0, reportTo = static_cast<std::size_t>(-1);
};

/// The noise of every IMU's residual over `series` (the whole record, or a leading stretch).
ConsistencyNoise estimateConsistencyNoise(const std::map<int, EpochSeries>& series,
                                          const std::map<int, Eigen::Vector3d>& leverArmFromCentroid, double rateHz,
                                          const ConsistencyOptions& options);

/// The test over the whole record, its noise measured from the record itself.
ConsistencyResult runConsistencyTest(const std::map<int, EpochSeries>& series,
                                     const std::map<int, Eigen::Vector3d>& leverArmFromCentroid,
                                     double rateHz, const ConsistencyOptions& options, WarningLog& warnings);

/// The test with a given noise (estimated elsewhere), over a block of a record.
ConsistencyResult runConsistencyTest(const std::map<int, EpochSeries>& series,
                                     const std::map<int, Eigen::Vector3d>& leverArmFromCentroid, double rateHz,
                                     const ConsistencyOptions& options, const ConsistencyNoise& noise,
                                     const ConsistencyBlock& block, WarningLog& warnings);

}  // namespace slipguard::imu
