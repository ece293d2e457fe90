# slipguard simulate scenario: a 15-minute drive 10 km from its base (issue 24, long baselines),
# GPS + Galileo + BeiDou dual frequency at 1 Hz on the nominal constellation: no outages and no
# slips, so what is measured is the atmosphere. The ionosphere the base sees is Klobuchar's;
# the rover's is larger by iono_residual_per_km x 10 km x a gain N(0, 1) per satellite (about
# 1.5 mm/km at zenith on L1 here, the figure of the issue), so its double differences keep
# centimetres to decimetres of ionosphere. Each receiver has a residual zenith wet delay drawn
# N(0, 0.01 m) that then walks 1 cm per sqrt(h), mapped 1/sin(el). 30 s standing still first.
# Every key is explained in data/sim_drive.yaml.
seed: 41
start_time: "2024-06-24 08:25:00"
duration_s: 900
base_llh_deg: [35.1548, 136.9661, 60.0]
rover_start_enu_m: [7071.1, 7071.1, 0.0]
initial_heading_deg: 30
truth_rate_hz: 1
trajectory:
  - {type: static, duration_s: 30}
  - {type: straight, duration_s: 40, speed_mps: 12, blend_s: 10}
  - {type: turn, duration_s: 15, angle_deg: 90}
  - {type: segment, duration_s: 200, speed_mps: 10, yaw_rate_dps: 1.8, blend_s: 15}
  - {type: segment, duration_s: 40, yaw_rate_dps: 0, blend_s: 15}
  - {type: figure_eight, duration_s: 120, speed_mps: 8}
  - {type: segment, duration_s: 200, speed_mps: 12, yaw_rate_dps: -1.5, blend_s: 15}
  - {type: segment, duration_s: 40, yaw_rate_dps: 0, blend_s: 15}
  - {type: turn, duration_s: 20, angle_deg: -120}
  - {type: straight, duration_s: 150, speed_mps: 10, blend_s: 10}
  - {type: stop, duration_s: 45, blend_s: 15}
vibration:
  attitude_amplitude_deg: [0.3, 0.3, 0.1]
  vertical_amplitude_m: 0.002
  frequencies_hz: [0.9, 1.7, 3.1]
  full_amplitude_speed_mps: 5
board:
  rate_hz: 100
  error_model: true
  lever_arm_antenna_m: [0.0, 0.0, 0.10]
  layout: {count: 4, side_m: 0.010, model: MPU6050}
gnss:
  rate_hz: 1
  constellation: nominal
  systems: [G, E, C]
  signals: {G: [L1C, L2W], E: [L1C, L5Q], C: [L2I, L6I]}
  elevation_mask_deg: 10
  multipath: {code_m: 0.25, phase_m: 0.0015, tau_s: 20}
  iono_residual_per_km: 3.0e-4
  tropo_wet_sigma_m: 0.01
  tropo_wet_walk_m_per_sqrt_h: 0.01
