# slipguard simulate scenario: data/sim_drive_2hz.yaml with urban multipath bursts at the rover
# (one per satellite and minute, 3 s, 3 cm carrier / 1.5 m code): a harder case than it, where
# the batch's slip repair falls behind the window's (README, "Cycle slips": not done).
# The base scenario: the demo drive
# (data/sim_drive.yaml, every key documented there) at 2 Hz, with stronger urban multipath
# (carrier 4 mm at zenith, 10 s correlation), three tunnels (5, 8 and 6 s: every satellite lost
# and re-acquired with new ambiguities) and 36 injected carrier slips, most without LLI.
# Run: slipguard simulate data/sim_drive_2hz_bursts.yaml -o out/sim
seed: 31
start_time: "2024-06-24 08:25:00"         # GPST calendar time (or start_gpst: 1403252700)
duration_s: 300                           # length of the run, s
base_llh_deg: [35.1548, 136.9661, 60.0]   # base antenna: lat, lon (deg), ellipsoidal height (m)
rover_start_enu_m: [120.0, -60.0, 0.0]    # board origin at t = 0, east/north/up of the base [0 0 0]
initial_heading_deg: 30                   # clockwise from north [0]
truth_rate_hz: 10                         # rows per second in truth.csv [10]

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

vibration:
  attitude_amplitude_deg: [0.3, 0.3, 0.1]
  vertical_amplitude_m: 0.002
  frequencies_hz: [0.9, 1.7, 3.1]
  full_amplitude_speed_mps: 5             # half the amplitude at this speed, > 0 [5]

board:
  rate_hz: 100                            # IMU sample rate [100]
  error_model: true                       # false: ideal sensors, SI output, no calib files [true]
  max_timing_offset_s: 0.002              # each IMU samples at its own offset in [0, this) [0.002]
  lever_arm_antenna_m: [0.0, 0.0, 0.10]   # antenna phase centre in the board frame [0 0 0.1]
  layout: {count: 4, side_m: 0.010, model: MPU6050}   # MPU6050 or ADIS16465 presets

gnss:
  enabled: true                           # false: IMU and truth only [true]
  rate_hz: 2
  constellation: nominal                  # GPS 24/6/2, Galileo 24/3/1, BeiDou MEO 24/3/1 [nominal]
  systems: [G, E, C]                      # [G, E, C]
  signals: {G: [L1C, L2W], E: [L1C, L5Q], C: [L2I, L6I]}   # carriers per system [these]
  elevation_mask_deg: 10                  # satellites below are not tracked [10]
  code_sigma_m: 0.15                      # zenith code noise, scaled by 1/sin(el) [0.15]
  phase_sigma_m: 0.001                    # zenith carrier noise (m) [0.001]
  doppler_sigma_hz: 0.03                  # [0.03]
  multipath: {code_m: 0.6, phase_m: 0.004, tau_s: 10, bursts_per_min: 1, burst_s: 3, burst_phase_m: 0.03, burst_code_m: 1.5}
  iono_residual_per_km: 3.0e-4            # rover-only extra ionosphere, fraction of the delay per km of baseline
  tropo_residual_m: 0.0                   # rover-only zenith troposphere error, mapped 1/sin(el) [0]
  receiver_clock_drift: 1.0e-8            # receivers' clock drift bound, s/s [1e-8]

outages:
  - {start_s: 60, duration_s: 30, below_elevation_deg: 35, azimuth_deg: [90, 270], label: trees south}
  - {start_s: 123, duration_s: 2, label: overpass}
  - {start_s: 125, duration_s: 75, below_elevation_deg: 40, azimuth_deg: [20, 160], label: downtown east}
  - {start_s: 125, duration_s: 75, below_elevation_deg: 40, azimuth_deg: [200, 340], label: downtown west}
  - {start_s: 100, duration_s: 5, label: tunnel 1}
  - {start_s: 200, duration_s: 8, label: tunnel 2}
  - {start_s: 265, duration_s: 6, label: tunnel 3}
  - {start_s: 243, duration_s: 2, label: overpass}

slips:
  listed:                                 # at the first epoch at or after time_s
    - {time_s: 95, sat: G04, signal: L1C, cycles: 3, lli: false}
  random:                                 # 4 in 5 of these come without LLI
    count: 30
    start_s: 40                           # window [0, duration]
    end_s: 290
    max_cycles: 10                        # |cycles| uniform in 1..max_cycles [10]
    lli_probability: 0.25
    both_bands_probability: 0.3           # the same jump on all carriers of the satellite [0.3]
