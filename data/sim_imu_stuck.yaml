# slipguard simulate scenario: data/sim_drive.yaml with IMU 1 stuck from 150 s on (its output
# repeats its last sample). Everything but board.faults is sim_drive.yaml's
# (tests/sim/fault_scenarios_test.cpp keeps them in step); every key is explained there.
seed: 11
start_time: "2024-06-24 08:25:00"
duration_s: 300
base_llh_deg: [35.1548, 136.9661, 60.0]
rover_start_enu_m: [120.0, -60.0, 0.0]
initial_heading_deg: 30
truth_rate_hz: 10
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
  full_amplitude_speed_mps: 5
board:
  rate_hz: 100
  error_model: true
  max_timing_offset_s: 0.002
  lever_arm_antenna_m: [0.0, 0.0, 0.10]
  layout: {count: 4, side_m: 0.010, model: MPU6050}
  faults:
    - {imu: 1, start_s: 150, type: stuck}
gnss:
  enabled: true
  rate_hz: 1
  constellation: nominal
  systems: [G, E, C]
  signals: {G: [L1C, L2W], E: [L1C, L5Q], C: [L2I, L6I]}
  elevation_mask_deg: 10
  code_sigma_m: 0.15
  phase_sigma_m: 0.001
  doppler_sigma_hz: 0.03
  multipath: {code_m: 0.5, phase_m: 0.003, tau_s: 20}
  iono_residual_per_km: 3.0e-4
  tropo_residual_m: 0.0
  receiver_clock_drift: 1.0e-8
outages:
  - {start_s: 60, duration_s: 30, below_elevation_deg: 35, azimuth_deg: [90, 270], label: trees south}
  - {start_s: 123, duration_s: 2, label: overpass}
  - {start_s: 125, duration_s: 75, below_elevation_deg: 40, azimuth_deg: [20, 160], label: downtown east}
  - {start_s: 125, duration_s: 75, below_elevation_deg: 40, azimuth_deg: [200, 340], label: downtown west}
  - {start_s: 200, duration_s: 8, label: tunnel}
  - {start_s: 243, duration_s: 2, label: overpass}
slips:
  listed:
    - {time_s: 95, sat: G04, signal: L1C, cycles: 3, lli: false}
  random:
    count: 40
    start_s: 40
    end_s: 290
    max_cycles: 10
    lli_probability: 0.2
    both_bands_probability: 0.3
