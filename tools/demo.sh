#!/usr/bin/env bash
# Installs what is missing, builds slipguard and runs its main job on bundled data: a simulated
# drive solved with the IMU cluster, one IMU and GNSS-only beside RTKLIB, ending with one table of
# the five runs. Outputs go to demo_out/.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
"$ROOT/tools/install-deps.sh"
"$ROOT/tools/build.sh"
BIN="${SLIPGUARD_BUILD_DIR:-$ROOT/build}/slipguard"
OUT="$ROOT/demo_out"
mkdir -p "$OUT"
"$BIN" --version

# Simulate the bundled drive (nominal constellation: needs nothing from outside) and summarise it.
echo "== simulate: data/sim_drive.yaml -> demo_out/sim"
"$BIN" simulate "$ROOT/data/sim_drive.yaml" -o "$OUT/sim"
SIM="$OUT/sim"
echo "  written: $(cd "$SIM" && ls | tr '\n' ' ')"
echo "  rover epochs: $(grep -c '^>' "$SIM/rover.obs"), base epochs: $(grep -c '^>' "$SIM/base.obs")"
echo "  slips in slips_truth.csv: $(awk -F, 'NR > 1 && $6 == "injected"' "$SIM/slips_truth.csv" | wc -l) injected" \
     "($(awk -F, 'NR > 1 && $6 == "injected" && $5 == 1' "$SIM/slips_truth.csv" | wc -l) with LLI)," \
     "$(awk -F, 'NR > 1 && $6 == "reacquisition"' "$SIM/slips_truth.csv" | wc -l) reacquisition jumps"

# Single-point positions of the simulated rover, scored against the simulator's truth.
echo "== spp: simulated rover -> demo_out/sim_spp.pos"
"$BIN" spp "$SIM/rover.obs" "$SIM/brdc.nav" -o "$OUT/sim_spp.pos" | sed 's/^/  /'
echo "  vs truth: $("$BIN" evaluate --solution "$OUT/sim_spp.pos" --truth "$SIM/truth.csv")"

# The main job: the same drive solved by the factor-graph smoother with the fused 4-IMU cluster
# (data/solve_example.yaml), with IMU 0 alone and GNSS-only, beside RTKLIB forward and combined
# (data/rtklib_rtk.conf: kinematic L1+L2, G+E+C as the smoother), each timed and scored against the
# simulator's truth with `slipguard evaluate`, in one table (tools/demo_table.py).
RUNS="$OUT/runs.tsv"
: > "$RUNS"
# run LABEL SOLUTION.pos COMMAND...: runs COMMAND (its output indented), appends LABEL, its wall
# time and the evaluate JSON of SOLUTION.pos to runs.tsv (with the slip scores where the run
# wrote slips.csv beside it).
run() {
  local label="$1" pos="$2" t0 t1 dir
  shift 2
  t0=$EPOCHREALTIME
  "$@" | sed 's/^/  /'
  t1=$EPOCHREALTIME
  dir=$(dirname "$pos")
  local slips=()
  [ -f "$dir/slips.csv" ] && slips=(--slips "$dir/slips.csv" --slips-truth "$SIM/slips_truth.csv"
    --observed "$dir/ambiguities.csv" --rover "$SIM/rover.obs"
    --ambiguities "$dir/ambiguities.csv" --ambiguities-truth "$SIM/ambiguities_truth.csv")
  printf '%s\t%s\t%s\n' "$label" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" \
    "$("$BIN" evaluate --solution "$pos" --truth "$SIM/truth.csv" "${slips[@]}")" >> "$RUNS"
}
echo "== solve: factor-graph smoother, 4 x MPU6050 fused (data/solve_example.yaml) -> demo_out/solve"
run "slipguard solve, 4-IMU cluster" "$OUT/solve/solution.pos" "$BIN" solve "$ROOT/data/solve_example.yaml" --plots
/usr/bin/python3 "$ROOT/tools/plot_solution.py" "$OUT/solve" --truth "$SIM/truth.csv" -o "$OUT/solve/solution_vs_truth.png" &&
  echo "  wrote $OUT/solve/solution_vs_truth.png (error vs truth, residuals, ambiguities)"
echo "== solve: IMU 0 alone (--imu-select 0) -> demo_out/solve_imu0"
run "slipguard solve, IMU 0 alone" "$OUT/solve_imu0/solution.pos" \
  "$BIN" solve "$ROOT/data/solve_example.yaml" --imu-select 0 --out "$OUT/solve_imu0"
echo "== solve: GNSS-only (--no-imu) -> demo_out/solve_gnss"
run "slipguard solve, GNSS-only" "$OUT/solve_gnss/solution.pos" \
  "$BIN" solve "$ROOT/data/solve_example.yaml" --no-imu --out "$OUT/solve_gnss"
echo "== solve --mode window: the same cluster run epoch by epoch (near-real-time) -> demo_out/solve_window"
run "slipguard solve --mode window, 4-IMU cluster" "$OUT/solve_window/solution.pos" \
  "$BIN" solve "$ROOT/data/solve_example.yaml" --mode window --out "$OUT/solve_window"
if command -v rnx2rtkp >/dev/null; then
  echo "== RTKLIB rnx2rtkp, forward and combined (forward + backward) -> demo_out/sim_rtklib*.pos"
  sed 's/^pos1-soltype .*/pos1-soltype       =combined/' "$ROOT/data/rtklib_rtk.conf" > "$OUT/rtklib_combined.conf"
  for soltype in forward combined; do
    conf="$ROOT/data/rtklib_rtk.conf" pos="$OUT/sim_rtklib.pos"
    [ "$soltype" = combined ] && conf="$OUT/rtklib_combined.conf" pos="$OUT/sim_rtklib_combined.pos"
    run "RTKLIB rnx2rtkp, $soltype" "$pos" \
      rnx2rtkp -k "$conf" -o "$pos" "$SIM/rover.obs" "$SIM/base.obs" "$SIM/brdc.nav" 2>/dev/null
  done
else
  echo "== RTKLIB: rnx2rtkp not installed (Debian package rtklib): its rows are left out"
fi
# The IMU array: fuse the four simulated MPU6050 into one virtual IMU, and IMU 0 alone; both noise
# models come from the Allan analysis of the same static first 28 s (too short to reach the Allan
# minimum, so bias instability is an upper bound for both); then compare them with a mid-grade IMU.
echo "== fuse: 4 x MPU6050 -> demo_out/fused.csv, demo_out/cluster_noise.yaml"
"$BIN" fuse "$SIM/imu.csv" --cluster "$SIM/cluster.yaml" -o "$OUT/fused.csv" \
  --noise "$OUT/cluster_noise.yaml" --noise-window 0 28 | sed 's/^/  /'
echo "== fuse: IMU 0 alone -> demo_out/single_noise.yaml"
"$BIN" fuse "$SIM/imu.csv" --cluster "$SIM/cluster.yaml" --imus 0 -o "$OUT/single.csv" \
  --noise "$OUT/single_noise.yaml" --noise-window 0 28 | grep "noise model" | sed 's/^/  /'
echo "== compare-imus: one MPU6050 vs the cluster vs ADIS16465 -> demo_out/compare (table + PNG plots)"
"$BIN" compare-imus --single-noise "$OUT/single_noise.yaml" --cluster-noise "$OUT/cluster_noise.yaml" \
  -o "$OUT/compare" | sed 's/^/  /'

# A real recording, where the shared data sits beside the clone.
NAGOYA="$ROOT/../shared/data/nagoya_static"
if [ -d "$NAGOYA" ]; then
  echo "== spp: real Septentrio data (../shared/data/nagoya_static) -> demo_out/nagoya_spp.pos"
  "$BIN" spp "$NAGOYA/rover.obs" "$NAGOYA/base.nav" -o "$OUT/nagoya_spp.pos" | sed 's/^/  /'
  echo "  vs surveyed truth: $("$BIN" evaluate --solution "$OUT/nagoya_spp.pos" --truth-llh 35.13469901 136.97757549 104.8626)"
  echo "== solve: the same real data, RTK batch smoother (G+E+C+J, L1+L2) -> demo_out/nagoya_solve"
  mkdir -p "$OUT/nagoya_solve"
  printf 'rover: %s\nbase: %s\nnav: [%s]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\noutput_dir: .\n' \
    "$NAGOYA/rover.obs" "$NAGOYA/base.obs" "$NAGOYA/base.nav" > "$OUT/nagoya_solve/solve.yaml"
  "$BIN" solve "$OUT/nagoya_solve/solve.yaml" | sed 's/^/  /'
  echo "  vs surveyed truth: $("$BIN" evaluate --solution "$OUT/nagoya_solve/solution.pos" --truth-llh 35.13469901 136.97757549 104.8626)"
fi
echo "== the simulated drive, $(wc -l < "$RUNS") ways: each run scored against demo_out/sim/truth.csv (also demo_out/demo_table.md)"
/usr/bin/python3 "$ROOT/tools/demo_table.py" "$RUNS" -o "$OUT/demo_table.md" | sed 's/^/  /'
echo "  fix % of the epochs each run wrote (IMU-only states in the tunnel and under the overpasses: scored apart in 'in GNSS gaps'); a wrong fix is > 10 cm from the truth;"
echo "  seconds: wall time of each command (the cluster run's includes drawing its solution.png)"
echo "== done: outputs in demo_out/ (cluster run vs truth: demo_out/solve/solution_vs_truth.png)"
