#pragma once
// Allan analysis of a whole cluster: every IMU and axis and the fused signal, over chosen
// stretches of a record (the longest static interval, all static intervals pooled, or a given
// window), plus the inter-sensor noise correlation that explains a cluster gain short of sqrt(N).
//
// Pooled over several static stretches s, the overlapping Allan variance at cluster size m sums
// the squared second differences of every stretch long enough for it (NIST SP 1065 §5.2.4 per
// stretch) and divides by the total number of terms. For N IMUs whose white noises have equal
// variance and mean pairwise correlation rho, the mean of the N has
//   sigma_cluster / sigma_single = sqrt((1 + (N - 1) rho) / N)
// (1/2 for N = 4, rho = 0).
//
// The IMUs were interpolated onto the cluster epochs (epoch_series.h), which lowers the short-tau
// curve of each and of their weighted sum by a known shape (interpolation_noise.h): the white
// noise is fitted with it, b being the IMU's mean u (1 - u) over the analysed epochs and, for the
// cluster, the mix sum_i w_i^2 s_i^2 b_i / sum_i w_i^2 s_i^2 of its IMUs (weights w, per-sample
// noise s from the fusion). The curves written stay as measured.
//
// Files: allan.csv  imu,sensor,axis,tau_s,adev_si,lower_si,upper_si,edf
//        allan_params.csv (DESIGN.md) imu,sensor,axis,white_si,bias_instability_si,bi_tau_s,rrw_si,
//                 arw_deg_rt_h,vrw_mg_rt_hz,bi_deg_h,bi_mg  (the draft's units; each row fills
//                 the pair of its sensor)
#include "slipguard/imu/allan_deviation.h"
#include "slipguard/imu/allan_parameters.h"
#include "slipguard/imu/cluster_fusion.h"
#include "slipguard/imu/noise_model.h"
#include "slipguard/imu/static_intervals.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace slipguard::imu {

struct AllanSeries {
  std::string imu;     // the IMU id, or "cluster"
  std::string sensor;  // "gyro" | "accel"
  int axis = 0;
  std::vector<AllanPoint> curve;
  AllanParameters params;
  long samples = 0;
  double interpolationMix = 0;  // b the white noise was fitted with
};

/// Pooled overlapping Allan deviation over several stretches of one signal.
std::vector<AllanPoint> pooledAllanDeviation(const std::vector<std::vector<double>>& stretches, double dtS,
                                             const AllanOptions& options = {});

/// Every IMU of the fusion and the cluster, both sensors, three axes, over `stretches` (epoch
/// index ranges; an IMU's epochs where it is out are left out of its stretches).
std::vector<AllanSeries> analyseCluster(const FusionResult& fusion, const std::vector<StaticInterval>& stretches,
                                        double rateHz, double g0 = 9.80665);

/// Mean pairwise correlation of the IMUs' noise per sensor and axis (first differences over
/// the stretches, so slow common motion does not count); [sensor][axis].
struct NoiseCorrelation {
  double meanRho[2][3] = {{0, 0, 0}, {0, 0, 0}};
  int imus = 0;
};
NoiseCorrelation noiseCorrelation(const FusionResult& fusion, const std::vector<StaticInterval>& stretches);

void writeAllanCsv(const std::string& path, const std::vector<AllanSeries>& series);
void writeAllanParamsCsv(const std::string& path, const std::vector<AllanSeries>& series, double g0 = 9.80665);

/// The draft's Tables 3-6 (accel BI mg, VRW mg/sqrt(Hz), gyro BI deg/h, ARW deg/sqrt(h)):
/// rows = axes, columns = IMUs then Cluster.
void printAllanTables(std::ostream& out, const std::vector<AllanSeries>& series, double g0 = 9.80665);

/// Where to analyse: the static intervals of the fused output (all of them, or the longest),
/// or an explicit window [t0, t1) in seconds since the first epoch.
std::vector<StaticInterval> staticStretches(const FusionResult& fusion, double rateHz, bool all);
/// The window must lie inside the record (a tolerance of one epoch at the end); errors name
/// `option` (e.g. "--noise-window"), the window and the record's span.
StaticInterval windowStretch(const FusionResult& fusion, double rateHz, double t0S, double t1S,
                             const std::string& option = "analysis window");

/// The noise model of the fused signal ("cluster" rows of `series`): white noise, bias
/// instability and bias random walk (or its bound, bias_random_walk_source: bias_instability).
ImuNoiseModel clusterNoiseModel(const std::vector<AllanSeries>& series, const FusionResult& fusion, double rateHz,
                                const std::vector<StaticInterval>& stretches);

/// The draft's units.
double arwDegPerRootHour(double radPerRootS);
double vrwMgPerRootHz(double mpsPerRootS, double g0 = 9.80665);
double biDegPerHour(double radPerS);
double biMg(double mps2, double g0 = 9.80665);

}  // namespace slipguard::imu
