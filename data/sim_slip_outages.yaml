# slipguard simulate scenario for the cycle-slip table (issue 10, "the cluster makes the
# difference"): a 250 s drive in open sky on the nominal constellation, cut by five GNSS gaps of
# 1, 2, 5, 10 and 20 s in which every satellite is lost (each returns with new ambiguities and
# LLI set: the re-acquisitions the smoother repairs when the IMU bridges the gap), at least 30 s
# of open sky between them, and about 40 slip events without LLI while tracking (~30 random of
# 1..10 cycles, 10 listed of 1 or 2 cycles so that the small classes are not left to a few draws).
# tests/graph/solve_slip_table_test.cpp solves it with the 4-IMU cluster, with IMU 0 alone and
# without IMU and prints the table by slip size and by outage length.
# Keys as in data/sim_drive.yaml (every key documented there).
# Run: slipguard simulate data/sim_slip_outages.yaml -o out/sim
seed: 23
start_time: "2024-06-24 08:25:00"
duration_s: 250
base_llh_deg: [35.1548, 136.9661, 60.0]
rover_start_enu_m: [120.0, -60.0, 0.0]
initial_heading_deg: 30
truth_rate_hz: 10

# 30 s standing still first: the IMU's alignment and the noise model measured on it.
trajectory:
  - {type: static, duration_s: 30}
  - {type: straight, duration_s: 25, speed_mps: 10, blend_s: 8, label: accelerate}
  - {type: turn, duration_s: 12, angle_deg: 90}
  - {type: straight, duration_s: 25, speed_mps: 13, blend_s: 6}
  - {type: turn, duration_s: 10, angle_deg: -120}
  - {type: figure_eight, duration_s: 60, speed_mps: 6}
  - {type: segment, duration_s: 40, speed_mps: 9, yaw_rate_dps: 2.5, blend_s: 10}
  - {type: stop, duration_s: 48, blend_s: 10}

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

# Every satellite lost (no elevation/azimuth limit): a GNSS gap of duration_s epochs-worth; the
# rover file misses the epochs in [start_s, start_s + duration_s).
outages:
  - {start_s: 45, duration_s: 1, label: gap 1 s}
  - {start_s: 80, duration_s: 2, label: gap 2 s}
  - {start_s: 115, duration_s: 5, label: gap 5 s}
  - {start_s: 155, duration_s: 10, label: gap 10 s}
  - {start_s: 200, duration_s: 20, label: gap 20 s}

# Slips: half the drawn slips are of 6..10 cycles, so ten small events are listed, four of them
# the same cycle on both bands (the hard case for the pre-screens: the wide lane does not move
# and the geometry-free combination moves by lambda1 - lambda2 only, 4.4 cm on BeiDou B1I/B3I);
# none has LLI. A slip drawn in a gap or at a re-acquisition epoch is dropped (only satellites
# tracked since the previous epoch slip): 34 drawn give 29 events here, 47 carrier slips in all.
slips:
  listed:
    - {time_s: 38, sat: G05, signal: L1C, cycles: 1, lli: false}
    - {time_s: 52, sat: E02, signal: L5Q, cycles: -2, lli: false}
    - {time_s: 63, sat: C26, signal: L2I, cycles: -1, lli: false}   # both bands, one event
    - {time_s: 63, sat: C26, signal: L6I, cycles: -1, lli: false}
    - {time_s: 93, sat: G15, signal: L1C, cycles: 2, lli: false}
    - {time_s: 105, sat: C38, signal: L2I, cycles: 1, lli: false}
    - {time_s: 105, sat: C38, signal: L6I, cycles: 1, lli: false}
    - {time_s: 130, sat: E08, signal: L5Q, cycles: -2, lli: false}
    - {time_s: 142, sat: G12, signal: L1C, cycles: -1, lli: false}
    - {time_s: 142, sat: G12, signal: L2W, cycles: -1, lli: false}
    - {time_s: 175, sat: C31, signal: L6I, cycles: 2, lli: false}
    - {time_s: 188, sat: G19, signal: L1C, cycles: 1, lli: false}
    - {time_s: 188, sat: G19, signal: L2W, cycles: 1, lli: false}
    - {time_s: 230, sat: E16, signal: L1C, cycles: -2, lli: false}
  random:
    count: 34
    start_s: 32
    end_s: 248
    max_cycles: 10
    lli_probability: 0.0
    both_bands_probability: 0.3
