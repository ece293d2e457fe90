#pragma once
// Each IMU resampled onto the cluster's epochs. The IMUs of a board are not sampled at the same
// instants (sub-2 ms offsets in sim_drive_a), so every IMU is linearly interpolated between the
// two samples that bracket each epoch; an epoch whose bracket is wider than `maxGapS` (the IMU
// dropped out) is marked unavailable. Epochs are t0 + k / rate, exact in GpsTime.
//
// Why linear interpolation and not the nearest sample: it keeps the timing right (a nearest
// sample is up to half an interval, 5 ms at 100 Hz, off: an error that grows with the rate of
// change of the motion), and it keeps the white-noise density: a sum over M epochs, which is what
// the preintegration forms, has the variance of M raw samples (to 2 u (1 - u) of one sample).
// (Resampling the increments, each sample held over its interval and the integral differenced at
// the epochs, is the same linear interpolation.) What it lowers is each single sample's variance,
// and it correlates neighbours (interpolation_noise.h): estimators reading single samples or
// short taus took that for less noise (the fused white noise read 6 % low at a 1 ms offset, 21 %
// at 5 ms). So the fraction u of every epoch is kept here and the noise estimators divide its
// known effect out (noise_estimation.h, allan_analysis.h): the weights and the written noise model
// are the IMUs' own noise density, which is the noise the preintegration sees.
#include "slipguard/core/time.h"
#include "slipguard/core/warnings.h"
#include "slipguard/imu/board_samples.h"

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <vector>

namespace slipguard::imu {

inline constexpr const char* kWarnImuGap = "imu_gap";
inline constexpr const char* kWarnStuckOutput = "imu_stuck_output";

/// The epochs t0 + k / rateHz covering [first, last] sample of any IMU; t0 is the first sample
/// time rounded up to a whole multiple of 1 / rateHz within its second.
std::vector<GpsTime> clusterEpochs(const std::map<int, std::vector<BoardSample>>& samples, double rateHz);

/// One IMU on the cluster epochs.
struct EpochSeries {
  std::vector<Eigen::Vector3d> gyro, accel;  // board frame, SI
  std::vector<std::uint8_t> available;       // bracketed by samples no further apart than maxGapS
  std::vector<std::uint8_t> stuck;           // a bracketing sample belongs to a stuck run
  std::vector<std::uint8_t> saturated;       // a bracketing sample is at full scale
  std::vector<double> fraction;              // u: epoch = (1 - u) earlier + u later sample (0 on a sample)
};

/// Marks runs of at least `minRun` consecutive samples whose six raw values are all identical
/// (a frozen sensor); each run is counted once in `warnings`.
std::vector<std::uint8_t> findStuckSamples(const std::vector<BoardSample>& samples, int minRun, int imuId,
                                           WarningLog& warnings, const std::string& file = "");

/// Resamples one IMU onto `epochs`; gaps wider than maxGapS are counted once each in `warnings`.
EpochSeries resampleOntoEpochs(const std::vector<BoardSample>& samples, const std::vector<std::uint8_t>& stuck,
                               const std::vector<GpsTime>& epochs, double maxGapS, int imuId, WarningLog& warnings);

}  // namespace slipguard::imu
