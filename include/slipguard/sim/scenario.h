#pragma once
// A simulation scenario, as read from SCENARIO.yaml. Every key is documented in the commented
// example data/sim_drive.yaml; defaults are given here next to each field. Degrees at the
// edges (YAML), SI inside.
#include "slipguard/core/time.h"
#include "slipguard/sim/imu_model.h"
#include "slipguard/sim/trajectory.h"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace slipguard::sim {

struct SimulatedImu {
  int id = 0;
  ImuModelSpec spec;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // board frame
  Eigen::Matrix3d R_board_sensor = Eigen::Matrix3d::Identity();
  std::optional<double> timing_offset_s;  // drawn in [0, max_timing_offset_s) when absent
};

/// An IMU fault from `start_s` on (the IMU's samples at or after that time since the start):
///   Stuck     the output repeats its last raw sample before start_s (counts or SI) for good;
///   BiasStep  the gyro and accel biases jump by the given amounts (board frame, SI), added
///             before quantisation and clipping, as a bias of the sensor would be.
struct ImuFaultSpec {
  enum class Type { Stuck, BiasStep };
  int imu = 0;  // board id
  double start_s = 0.0;
  Type type = Type::BiasStep;
  Eigen::Vector3d gyro_step_rps = Eigen::Vector3d::Zero();    // board frame
  Eigen::Vector3d accel_step_mps2 = Eigen::Vector3d::Zero();  // board frame
};

struct BoardSpec {
  std::vector<SimulatedImu> imus;
  std::vector<ImuFaultSpec> faults;
  double rate_hz = 100.0;
  double max_timing_offset_s = 0.002;
  Eigen::Vector3d lever_arm_antenna_m = Eigen::Vector3d(0.0, 0.0, 0.10);
  bool error_model = true;  // false: ideal sensors, SI output
};

/// Outage: all satellites, or only those below `below_elevation_rad` within the azimuth
/// sector [azimuth_from_rad, azimuth_to_rad] (clockwise, may wrap through north).
struct OutageSpec {
  double start_s = 0.0, duration_s = 0.0;
  bool all = true;
  double below_elevation_rad = 0.0;
  double azimuth_from_rad = 0.0, azimuth_to_rad = 0.0;
  std::string label;
};

struct ListedSlip {
  double time_s = 0.0;
  std::string sat;     // "G05"
  std::string signal;  // carrier code, e.g. "L1C"
  long cycles = 0;
  bool lli = false;
};

struct RandomSlips {
  int count = 0;
  double start_s = 0.0, end_s = 0.0;      // window (end 0: the scenario's end)
  int max_cycles = 10;                    // |cycles| uniform in 1..max_cycles
  double lli_probability = 0.3;
  double both_bands_probability = 0.3;    // the same jump on every carrier of the satellite
};

struct GnssSpec {
  double rate_hz = 1.0;
  std::string nav_file;  // a real broadcast nav file (resolved path); empty: nominal constellation
  std::vector<char> systems = {'G', 'E', 'C'};
  std::map<char, std::vector<std::string>> bands;  // per system, the carrier codes (L1C, L2W, ...)
  double elevation_mask_rad = 10.0 * 3.14159265358979323846 / 180.0;
  double code_sigma_m = 0.15;       // zenith, scaled by 1/sin(el)
  double phase_sigma_m = 0.001;
  double doppler_sigma_hz = 0.03;
  double multipath_code_m = 0.25;   // 1-sigma at low elevation, shrinking with sin(el)
  double multipath_phase_m = 0.0015;
  double multipath_tau_s = 20.0;
  // Urban multipath bursts at the rover (a reflection from a passing vehicle or a facade): per
  // satellite, bursts start at this rate and last burst_s, adding a Gauss-Markov error (1 s
  // correlation) of these 1-sigma sizes at any elevation (a random stream of their own: the other
  // noise is the same with and without them). 0: none.
  double multipath_bursts_per_min = 0.0;
  double multipath_burst_s = 3.0;
  double multipath_burst_phase_m = 0.02;
  double multipath_burst_code_m = 1.0;
  double iono_residual_per_km = 2e-6;  // fraction of the ionospheric delay per km of baseline... see sim
  double tropo_residual_m = 0.0;        // zenith wet residual, applied rover-only
  // A residual zenith wet delay of each receiver (what a model leaves): drawn N(0, sigma) at the
  // start, then a random walk (m per sqrt hour), mapped 1/sin(el) (not the estimator's Niell
  // function: the model mismatch stays in the data). A stream of its own: 0 leaves the rest unchanged.
  double tropo_wet_sigma_m = 0.0;
  double tropo_wet_walk_m_per_sqrt_h = 0.0;
  double receiver_clock_drift = 1e-8;   // s/s (rover and base start with different offsets)
  // A phase-centre offset of each receiver's antenna (east, north, up from the simulated point,
  // which stays the ARP): code and carrier are to ARP + PCO (to first order, range - PCO . e).
  Eigen::Vector3d rover_pco_enu_m = Eigen::Vector3d::Zero(), base_pco_enu_m = Eigen::Vector3d::Zero();
};

struct Scenario {
  std::string path;            // the file it was read from
  std::string text;            // its text (copied to the output)
  std::uint64_t seed = 1;
  GpsTime start;
  double duration_s = 60.0;
  Eigen::Vector3d base_ecef = Eigen::Vector3d::Zero();
  Eigen::Vector3d rover_start_enu_m = Eigen::Vector3d::Zero();  // board origin at t=0, ENU at base
  double initial_heading_rad = 0.0;
  std::vector<TrajectorySegment> segments;
  VibrationSpec vibration;
  BoardSpec board;
  bool simulate_gnss = true;
  GnssSpec gnss;
  std::vector<OutageSpec> outages;
  std::vector<ListedSlip> listed_slips;
  RandomSlips random_slips;
  /// IMU truth rate for truth.csv (Hz).
  double truth_rate_hz = 10.0;
};

/// Reads and checks a scenario; errors name the file, line and key.
Scenario loadScenario(const std::string& path);
/// The same from YAML text (for tests); `name` is used in messages and relative paths.
Scenario parseScenario(const std::string& text, const std::string& name);

}  // namespace slipguard::sim
