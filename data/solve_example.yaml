# Example configuration of `slipguard solve` (every key; paths are relative to this file).
# tools/demo.sh solves its simulated drive (demo_out/sim) with it: with the 4 IMUs, with
# --imu-select 0 and with --no-imu.
rover: ../demo_out/sim/rover.obs         # rover RINEX 2.1x / 3.0x observations (plain, .gz, .Z or Hatanaka;
                                         # or a list of pieces of one session: [a.obs, b.crx.gz])
base: ../demo_out/sim/base.obs           # base station observations (the same)
nav: [../demo_out/sim/brdc.nav]          # one or more broadcast navigation files (merged)
base_position: header                    # the base file's APPROX POSITION XYZ (the simulator's is the
                                         #   true point); or base_position_ecef: [x, y, z] (m) or
                                         #   base_position_llh: [lat_deg, lon_deg, h_m]: one is required.
# antex: igs14.atx                       # ANTEX 1.4: receiver PCO / PCV per frequency at both ends
# rover_antenna: "JAVRINGANT_DM   NONE"  # overrides the rover header's ANT # / TYPE (needs antex)
# base_antenna: "TRM59800.00     SCIS"   # the same for the base
# rover_antenna_delta_hen: [1.8, 0, 0]   # ARP above the marker [up, east, north] m, replacing the
                                         #   header's ANTENNA: DELTA H/E/N (solution.pos is the marker)
# base_antenna_delta_hen: [0.1, 0, 0]    # the same for the base (its ARP = marker + delta)
                                         #   Checked against the base's own single-point solution over
                                         #   its first 10 epochs: more than 30 m apart stops the solve.
# Live streams (window mode; README "Live streams"): rover / base may be a URI instead:
#   rover: ntrip://user:password@caster.example:2101/MOUNT  (ntrip1:// NTRIP 1), tcp://HOST:PORT,
#          serial:///dev/ttyUSB0:115200, - (stdin), or a recorded .rtcm3 / .ubx file
# rover_format: rtcm3                    # rtcm3 | ubx | rinex (default: told by the first bytes)
# base_format: rtcm3
# base_wait_s: 0.5                       # wait this long for a live base's epoch, then use the newest
# max_base_age_s: 30                     #   base epoch up to this old, with its age
# stream_timeout_s: 0                    # end when the rover is silent this long (0: never; Ctrl-C)
# stream_header_timeout_s: 30            # for a stream's first two epochs (and a 1005 / 1006)
# gga_interval_s: 0                      # NTRIP: the latest solution sent upstream as GGA every N s
# output: [tcp://:9000]                  # the head solution to any number of TCP clients, as
# output_format: nmea                    #   nmea (GGA + RMC) or pos (solution.pos lines)
imu: ../demo_out/sim/imu.csv             # IMU cluster log (raw counts); with cluster: the solve
cluster: ../demo_out/sim/cluster.yaml    #   fuses it and ties the epochs with preintegrated IMU
                                         #   factors (leave both out, or --no-imu: GNSS-only)
imu_select: [0, 1, 2, 3]                 # IMU ids to fuse (default: all; [0] = one MPU6050;
                                         #   --imu-select 0 overrides)
# imu_noise: noise.yaml                  # the fused IMU's noise model (`slipguard fuse --noise`);
                                         #   default: measured on the log's longest static stretch
mode: batch                              # batch (the whole session as one problem) or window (fixed-lag, epoch by epoch: graph/window_run.h)
window_s: 10                             # sliding-window length (window mode)
chunk_s: 1800                            # batch: a longer session is solved as chunks of this length (s) ...
overlap_s: 300                           #   ... overlapping by this (s, < chunk_s), stitched at the overlaps' middles
                                         #   (left out: 1800 epochs of the rover's interval, overlap a sixth of it)
systems: [G, E, C, J]                    # GPS, Galileo, BeiDou, QZSS; add R for GLONASS (float ambiguities only)
frequencies: 2                           # bands per system, the first N both receivers track of:
                                         #   GPS/QZSS L1 L2 L5, Galileo E1 E5b E5a, BeiDou B1I B2I B3I, GLONASS G1 G2
elevation_mask_deg: 15
output_dir: ../demo_out/solve            # solution.pos, states.csv, residuals.csv, ambiguities.csv, slips.csv, summary.json

# Measurement noise of one receiver: sigma^2(el) = a^2 + b^2 / sin^2(el), with a = b = these.
code_sigma_m: 0.3
carrier_sigma_m: 0.003
doppler_sigma_mps: 0.05
# Motion between GNSS epochs without IMU (GNSS-only): white-noise acceleration, spectral density (m^2/s^3).
motion_q_horizontal: 1.0
motion_q_vertical: 0.1
# ionosphere: auto                       # off | weighted | float; auto: off below 6 km, weighted beyond
# troposphere: auto                      # model | estimate; auto: estimate beyond 8 km or 200 m of height
# max_gap_s: 1.5                         # a signal missing longer starts a new ambiguity arc
                                         # (default 1.5 x the rover's interval)
# Integer ambiguity resolution (LAMBDA, wide-lane first, partial fixing).
ratio_threshold: 3.0                     # second-best / best squared norm
min_success_rate: 0.999                  # bootstrapping success rate of the fixed subset
min_fixed_ambiguities: 4                 # never fix a smaller set
# An epoch is reported fixed (Q=1) with held DD carriers agreeing with the solution
# (|residual| <= 4 sigma) from at least this many satellite pairs (this + 1 satellites, the
# references included) and a 3D position sigma of at most max_fixed_sigma_m.
min_fixed_per_epoch: 4
max_fixed_sigma_m: 0.05
max_iterations: 200                      # per solver stage; more is reported as not converged
# max_imu_bridge_s: 30                   # IMU sessions: GNSS gaps up to this long get IMU-only states
# Cycle slips: carrier residual steps after the float solve, the receiver's LLI, the
# pre-screens' flags and re-acquisitions break arcs; each break's jump is estimated and, where it
# validates (LAMBDA, the ratio and success-rate thresholds above), repaired (slips.csv).
slip_repair: true                        # false: breaks only start new arcs (nothing repaired)
slip_false_alarm: 1.0e-6                 # false-alarm probability of the residual step test, per epoch
max_slip_repair_gap_s: 60                # re-acquisitions after longer outages stay new arcs
