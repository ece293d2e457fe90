# slipguard simulate scenario: a 5-minute drive on the nominal constellation, through what makes
# RTK hard in a city: trees and a downtown street canyon that hide the low satellites, overpasses
# and an 8 s tunnel that cut them all (every satellite comes back with new ambiguities), urban
# multipath and 41 slip events, most of them without a loss-of-lock flag (49 carrier jumps, 37
# without LLI). RTKLIB with data/rtklib_rtk.conf (tools/demo.sh: G+E+C, navsys = 41, the systems
# slipguard solves) fixes 62 % of its epochs forward and 84 % combined, 2.2 / 1.6 % of those
# wrongly (it was 96 / 98 % with 12 random slips, half with LLI). It starts with 30 s standing
# still, for the IMU's alignment and its noise model.
# Every key is shown here with a comment; keys left out take the default in brackets.
# Run: slipguard simulate data/sim_drive.yaml -o out/sim
# Writes into the -o folder: imu.csv (raw counts), cluster.yaml, calib_imuN.yaml, truth.csv
# (antenna position/velocity, board attitude), imu_bias_truth.csv, scenario.yaml (this text), and
# with GNSS on: rover.obs, base.obs, brdc.nav (RINEX 3.04) and slips_truth.csv, ambiguities_truth.csv,
# ionosphere_truth.csv (each satellite's L1 slant delay at both receivers) and, with a wet delay,
# wet_delay_truth.csv.
# imu_bias_truth.csv, "gpst,imu,bgx,bgy,bgz,bax,bay,baz": each IMU's true bias that is left in its
# output after its calib_imuN.yaml is applied (what a user who calibrates with those files still
# has): run-to-run change since the calibration + in-run instability/random walk + fault bias
# steps; board frame, rad/s and m/s^2; one row per IMU each whole second (the value in that IMU's
# sample of the period starting then); none for an IMU while it is stuck. A snapshot: the fast
# instability components move it ~6 deg/h, ~0.08 mg per axis from one second to the next
# (MPU6050), so compare averages. Scale factor and misalignment are not in it (the calibration
# leaves them, as a bias-only one does): at rest (S + M) g adds about 0.2 % of g (~2 mg, 1 sigma)
# to the vertical accel, which a static bias estimate takes for bias; the file's # header gives
# each IMU's R_bs (I + S + M) R_bs^T so a comparison can take it out.
seed: 11                                  # random seed: same seed, same output [1]
start_time: "2024-06-24 08:25:00"         # GPST calendar time (or start_gpst: 1403252700)
duration_s: 300                           # length of the run, s
base_llh_deg: [35.1548, 136.9661, 60.0]   # base antenna: lat, lon (deg), ellipsoidal height (m)
                                          # (or base_ecef_m: [x, y, z])
rover_start_enu_m: [120.0, -60.0, 0.0]    # board origin at t = 0, east/north/up of the base [0 0 0]
initial_heading_deg: 30                   # clockwise from north [0]
truth_rate_hz: 10                         # rows per second in truth.csv [10]

# The drive: segments one after the other from t = 0. Speed (and heading rate) blend smoothly
# (quintic, so the acceleration is C^1) from the previous segment's values over blend_s
# [the whole segment], then hold. Types:
#   static / stop   speed -> 0, heading rate -> 0
#   straight        speed -> speed_mps [keep], heading rate -> 0
#   turn            turn through angle_deg (+ = right/clockwise) with a smooth heading-rate bump;
#                   must start at zero heading rate; speed_mps optional
#   figure_eight    a full right loop then a full left loop, each over half the duration
#   segment         general: speed_mps and yaw_rate_dps targets
# Each segment may carry a label: for messages.
trajectory:
  - {type: static, duration_s: 30}
  - {type: straight, duration_s: 25, speed_mps: 10, blend_s: 8, label: accelerate}
  - {type: turn, duration_s: 12, angle_deg: 90}
  - {type: straight, duration_s: 20, speed_mps: 13, blend_s: 6}
  - {type: stop, duration_s: 15, blend_s: 10}
  - {type: static, duration_s: 10}
  - {type: straight, duration_s: 15, speed_mps: 8, blend_s: 8}
  - {type: turn, duration_s: 10, angle_deg: -120}
  - {type: figure_eight, duration_s: 60, speed_mps: 6}
  - {type: segment, duration_s: 40, speed_mps: 9, yaw_rate_dps: 2.5, blend_s: 10}
  - {type: segment, duration_s: 20, yaw_rate_dps: 0, blend_s: 10}
  - {type: stop, duration_s: 43, blend_s: 10}

# Board vibration: per board axis (roll, pitch, yaw) the amplitude is split over the
# frequencies with random phases; vertical bounce likewise. [none]
# The amplitudes are those at speed: they are scaled by v^2 / (v^2 + v_ref^2) of the speed v,
# v_ref = full_amplitude_speed_mps, so a standing vehicle does not shake (the static stretches
# stay usable for the noise model: slipguard fuse ... --noise n.yaml --noise-window 0 28).
vibration:
  attitude_amplitude_deg: [0.3, 0.3, 0.1]
  vertical_amplitude_m: 0.002
  frequencies_hz: [0.9, 1.7, 3.1]
  full_amplitude_speed_mps: 5             # half the amplitude at this speed, > 0 [5]

# The IMU board. Either `imus` (a list) or `layout` (count IMUs on the corners of a square).
board:
  rate_hz: 100                            # IMU sample rate [100]
  error_model: true                       # false: ideal sensors, SI output, no calib files [true]
  max_timing_offset_s: 0.002              # each IMU samples at its own offset in [0, this) [0.002]
  lever_arm_antenna_m: [0.0, 0.0, 0.10]   # antenna phase centre in the board frame [0 0 0.1]
  layout: {count: 4, side_m: 0.010, model: MPU6050}   # MPU6050 or ADIS16465 presets
  # imus:                                 # alternative to layout:
  #   - {id: 0, model: MPU6050, position_m: [0.005, 0.005, 0.0],
  #      R_board_sensor: identity, timing_offset_s: 0.0004}
  # IMU faults [none], each from start_s (s since the start, in [0, duration_s)) on:
  #   stuck      the IMU repeats its last raw sample before start_s for the rest of the run
  #   bias_step  its gyro and/or accel bias jumps by gyro_dph (deg/h) and accel_mg (mg, 1 mg =
  #              9.80665e-3 m/s^2), board frame; steps on one IMU add up; in imu_bias_truth.csv
  # faults:                               # (data/sim_imu_fault.yaml uses them)
  #   - {imu: 2, start_s: 150, type: bias_step, gyro_dph: [0, 0, 500], accel_mg: [0, 0, 0]}
  #   - {imu: 1, start_s: 150, type: stuck}

gnss:
  enabled: true                           # false: IMU and truth only [true]
  rate_hz: 1                              # epochs per second [1]
  constellation: nominal                  # GPS 24/6/2, Galileo 24/3/1, BeiDou MEO 24/3/1 [nominal]
  # nav_file: ../shared/data/nagoya_static/base.nav   # or real broadcast ephemerides (relative to this file)
  systems: [G, E, C]                      # [G, E, C]
  signals: {G: [L1C, L2W], E: [L1C, L5Q], C: [L2I, L6I]}   # carriers per system [these]
  elevation_mask_deg: 10                  # satellites below are not tracked [10]
  code_sigma_m: 0.15                      # zenith code noise, scaled by 1/sin(el) [0.15]
  phase_sigma_m: 0.001                    # zenith carrier noise (m) [0.001]
  doppler_sigma_hz: 0.03                  # [0.03]
  multipath: {code_m: 0.5, phase_m: 0.003, tau_s: 20}   # Gauss-Markov, scale exp(-el/20deg), urban here
                                          # [code_m 0.25, phase_m 0.0015, tau_s 20]
                                          # + bursts at the rover (a reflection from a passing vehicle),
                                          # per satellite, at any elevation, 1 s correlation, a random
                                          # stream of their own: bursts_per_min [0], burst_s [3],
                                          # burst_phase_m [0.02], burst_code_m [1.0]
  iono_residual_per_km: 3.0e-4            # rover-only extra ionosphere, fraction of the delay per km of baseline
  tropo_residual_m: 0.0                   # rover-only zenith troposphere error, mapped 1/sin(el) [0]
  # tropo_wet_sigma_m: 0.015             # each receiver's residual zenith wet delay, drawn N(0, this) [0]
  # tropo_wet_walk_m_per_sqrt_h: 0.01     # ... then a random walk of this (m per sqrt h), mapped 1/sin(el) [0]
  receiver_clock_drift: 1.0e-8            # receivers' clock drift bound, s/s [1e-8]
  # rover_pco_enu_m: [0, 0, 0.10]         # antenna phase-centre offset east/north/up from the ARP [0 0 0]
  # base_pco_enu_m: [0, 0, 0]             # the same at the base (solve with an antex: that has them)

# Outages at the rover: all satellites, or those below an elevation in an azimuth sector
# (from -> to clockwise, degrees). A satellite that returns has new ambiguities and LLI set.
outages:
  - {start_s: 60, duration_s: 30, below_elevation_deg: 35, azimuth_deg: [90, 270], label: trees south}
  - {start_s: 123, duration_s: 2, label: overpass}
  # Downtown: tall buildings east and west hide everything below 40 deg there, up to the tunnel.
  - {start_s: 125, duration_s: 75, below_elevation_deg: 40, azimuth_deg: [20, 160], label: downtown east}
  - {start_s: 125, duration_s: 75, below_elevation_deg: 40, azimuth_deg: [200, 340], label: downtown west}
  - {start_s: 200, duration_s: 8, label: tunnel}
  - {start_s: 243, duration_s: 2, label: overpass}

# Cycle slips injected in the rover's carrier phase.
slips:
  listed:                                 # at the first epoch at or after time_s
    - {time_s: 95, sat: G04, signal: L1C, cycles: 3, lli: false}
  random:                                 # 4 in 5 of these come without LLI
    count: 40                             # [0]
    start_s: 40                           # window [0, duration]
    end_s: 290
    max_cycles: 10                        # |cycles| uniform in 1..max_cycles [10]
    lli_probability: 0.2                  # [0.3]
    both_bands_probability: 0.3           # the same jump on all carriers of the satellite [0.3]
