# slipguard simulate scenario for the chunked batch (issue 25): a 15-minute drive on the nominal
# constellation in open sky with two overpasses (every satellite lost for 2 s, back with new
# ambiguities and LLI set) and 30 random slips while tracking, most without LLI.
# tests/graph/solve_chunked_test.cpp solves it whole and as chunks of 300 s overlapping by 60 s
# (4 chunks) and compares them arc by arc. It starts with 30 s standing still (the IMU's
# alignment and noise model). Keys as in data/sim_drive.yaml (every key documented there).
# Run: slipguard simulate data/sim_drive_long.yaml -o out/sim
seed: 31
start_time: "2024-06-24 08:25:00"
duration_s: 900
base_llh_deg: [35.1548, 136.9661, 60.0]
rover_start_enu_m: [120.0, -60.0, 0.0]
initial_heading_deg: 30
truth_rate_hz: 1

trajectory:
  - {type: static, duration_s: 30}
  - {type: straight, duration_s: 25, speed_mps: 10, blend_s: 8, label: accelerate}
  - {type: turn, duration_s: 12, angle_deg: 90}
  - {type: straight, duration_s: 40, speed_mps: 12, blend_s: 6}
  - {type: figure_eight, duration_s: 120, speed_mps: 6}
  - {type: segment, duration_s: 60, speed_mps: 9, yaw_rate_dps: 2.5, blend_s: 10}
  - {type: segment, duration_s: 30, yaw_rate_dps: 0, blend_s: 10}
  - {type: stop, duration_s: 20, blend_s: 10}
  - {type: static, duration_s: 20}
  - {type: straight, duration_s: 40, speed_mps: 10, blend_s: 8}
  - {type: turn, duration_s: 12, angle_deg: -90}
  - {type: figure_eight, duration_s: 120, speed_mps: 6}
  - {type: segment, duration_s: 80, speed_mps: 8, yaw_rate_dps: -2.0, blend_s: 10}
  - {type: segment, duration_s: 40, yaw_rate_dps: 0, blend_s: 10}
  - {type: turn, duration_s: 12, angle_deg: 120}
  - {type: figure_eight, duration_s: 120, speed_mps: 6}
  - {type: segment, duration_s: 79, yaw_rate_dps: 0, blend_s: 10}
  - {type: stop, duration_s: 40, blend_s: 10}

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
  multipath: {code_m: 0.25, phase_m: 0.0015, tau_s: 20}
  iono_residual_per_km: 3.0e-4
  receiver_clock_drift: 1.0e-8

outages:
  - {start_s: 250, duration_s: 2, label: overpass}
  - {start_s: 610, duration_s: 2, label: overpass}

slips:
  random:
    count: 30
    start_s: 40
    end_s: 880
    max_cycles: 10
    lli_probability: 0.2
    both_bands_probability: 0.3
