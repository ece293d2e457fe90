#pragma once
// The IMU side of a solve: the cluster log fused into the virtual IMU (imu/ ClusterFusion with
// its fault exclusion, `imu_select` choosing the IMUs), the noise model the factors are given,
// and the antenna lever arm from the fused IMU.
//
// Noise model: `imu_noise: NOISE.yaml` (as `slipguard fuse --noise` writes it), or, without it,
// the same Allan analysis `fuse --noise` runs, on the log's static stretches: measured, not
// datasheet constants. A log with no static stretch and no imu_noise is an error.
//
// Span: the solve covers the GNSS epochs inside the fused IMU's span. An IMU log that starts
// late or stops early is not an error: the epochs outside are dropped with a counted warning
// (kWarnOutsideImuSpan), and a log that overlaps no GNSS epoch is an error. A gap inside the log
// longer than maxBridgedGapS (no usable IMU at all) is an error naming the time (the
// preintegration would bridge it with a straight line), or, with keepGaps (the sliding window,
// which ties the states across it by a motion model instead), a counted warning (kWarnImuGap)
// and an entry of `gaps`. The span is the fused samples' plus one
// sample interval at each end (the end samples held), so an IMU log that starts with the GNSS
// does cover its first epoch.
//
// The batch reads and fuses the log whole (readImuSession). The sliding window keeps only a
// stretch of it (graph/imu_stream.h: `windowed`): there every look-up checks that the times it
// asks for are kept and throws std::logic_error (an internal error, exit 2) where they are not,
// so a bookkeeping bug cannot quietly integrate the wrong samples.
#include "slipguard/core/time.h"
#include "slipguard/core/warnings.h"
#include "slipguard/imu/cluster_description.h"
#include "slipguard/imu/cluster_fusion.h"
#include "slipguard/imu/noise_model.h"
#include "slipguard/ins/preintegration.h"
#include "slipguard/io/progress.h"
#include "slipguard/io/solve_config.h"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace slipguard::graph {

inline constexpr const char* kWarnOutsideImuSpan = "gnss_epoch_outside_imu_span";
inline constexpr const char* kWarnImuGap = "imu_gap";

struct ImuSession {
  std::vector<ins::InertialSample> samples;  // the virtual IMU, body (board) frame, SI, time ordered
  bool windowed = false;                     // samples is the stretch the window needs (ImuStream)
  ins::PreintegrationNoise noise;
  Eigen::Vector3d gyroRandomWalk = Eigen::Vector3d::Zero();   // rad/s/sqrt(s)
  Eigen::Vector3d accelRandomWalk = Eigen::Vector3d::Zero();  // m/s^2/sqrt(s)
  Eigen::Vector3d leverArm = Eigen::Vector3d::Zero();  // antenna phase centre from the fused IMU, body frame
  imu::ImuNoiseModel noiseModel;
  std::vector<int> imusFused;
  std::map<int, double> gyroWeight, accelWeight;  // the fusion's weights, summing to 1
  int faultsExcluded = 0;
  double rateHz = 100.0;

  GpsTime first() const { return samples.front().t; }
  GpsTime last() const { return samples.back().t; }
  std::vector<std::pair<GpsTime, GpsTime>> gaps;  // (last sample before, first after), with keepGaps

  /// The samples, to preintegrate over [a, b] (windowed: throws std::logic_error unless kept).
  const std::vector<ins::InertialSample>& samplesOver(const GpsTime& a, const GpsTime& b) const;
  /// The sample nearest to t (for the body rate of the lever-arm velocity).
  const ins::InertialSample& nearest(const GpsTime& t) const;
  /// No gap lies between a and b (a < b): the preintegration from a to b measures the motion.
  bool covers(const GpsTime& a, const GpsTime& b) const;
};

struct ImuSessionOptions {
  double maxBridgedGapS = 0.5;
  bool keepGaps = false;  // a longer gap: a warning and an entry of ImuSession::gaps, not an error
};

/// Reads config.imu with config.cluster, fuses config.imuSelect (all when empty). Throws
/// slipguard::Error (naming the file) for an id the cluster does not describe or the log does
/// not contain, a log without samples, a missing noise model source, a gap inside the log
/// (unless options.keepGaps).
ImuSession readImuSession(const io::SolveConfig& config, WarningLog& warnings, const io::ProgressFn& progress = {},
                          const ImuSessionOptions& options = {});

// The pieces readImuSession and ImuStream share.
/// The fusion options of config (imu_select checked against the cluster).
imu::FusionOptions fusionOptionsOf(const io::SolveConfig& config, const imu::ClusterDescription& cluster);
/// Everything but the samples, from a fusion (the whole log's, or the leading stretch's):
/// weights, faults, lever arm, and the noise model (imu_noise, else the Allan analysis of the
/// fusion's longest static stretch; `where` names the stretch in the error when it has none).
void describeImuSession(ImuSession& session, const io::SolveConfig& config, const imu::ClusterDescription& cluster,
                        const imu::FusionResult& fusion, const std::string& where);
/// Appends a fused sample; a gap before it longer than maxBridgedGapS is an error or (keepGaps)
/// a counted warning and an entry of session.gaps. `previous` is the time of the sample before.
void appendImuSample(ImuSession& session, const ins::InertialSample& sample, const std::optional<GpsTime>& previous,
                     const ImuSessionOptions& options, WarningLog& warnings, const std::string& file);

}  // namespace slipguard::graph
