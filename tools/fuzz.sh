#!/usr/bin/env bash
# Builds the libFuzzer targets of the RINEX readers, the UBX and RTCM 3 decoders, the Compact RINEX decoder and the NTRIP client with clang (ASan + UBSan) in build-fuzz/ and
# runs each for SECONDS (default 60), seeded with the first few KB of the shared data's RINEX
# and UBX files (made at run time; nothing is copied into the repository). Exits non-zero on a crash,
# a sanitizer report, a leak or a timeout; the offending input is kept in build-fuzz/crashes/.
#   tools/fuzz.sh 20          # as tools/check.sh runs it
#   tools/fuzz.sh 600         # a longer run by hand
set -euo pipefail
SECONDS_PER_TARGET="${1:-60}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="${SLIPGUARD_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
JOBS="${SLIPGUARD_JOBS:-2}"
SHARED="${SLIPGUARD_SHARED_DATA:-$ROOT/../shared/data}"
CXX_FUZZ="${SLIPGUARD_FUZZ_CXX:-clang++}"
if ! command -v "$CXX_FUZZ" >/dev/null; then
  echo "fuzz: $CXX_FUZZ not found (tools/install-deps.sh installs clang)" >&2
  exit 1
fi

cmake -S "$ROOT" -B "$BUILD" -DCMAKE_CXX_COMPILER="$CXX_FUZZ" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DSLIPGUARD_FUZZ=ON -DSLIPGUARD_TESTS=OFF >/dev/null
TARGETS=(fuzz_rinex_obs fuzz_rinex_nav fuzz_ubx fuzz_compact_rinex fuzz_rtcm3 fuzz_ntrip)
cmake --build "$BUILD" -j "$JOBS" --target "${TARGETS[@]}" >/dev/null

# Seed corpora: heads of the real files (header plus a few epochs or records).
make_seeds() {  # kind pattern...
  local dir="$BUILD/seeds/$1"; shift
  rm -rf "$dir"; mkdir -p "$dir"
  local i=0
  for f in "$@"; do
    [ -f "$f" ] || continue
    for bytes in 1500 4096 12000; do
      head -c "$bytes" "$f" >"$dir/seed_${i}_$bytes"
    done
    i=$((i + 1))
  done
  # Always one seed, also where the shared data is absent.
  printf '     3.04           OBSERVATION DATA    M                   RINEX VERSION / TYPE\n' >"$dir/seed_minimal"
}
make_seeds obs "$SHARED"/nagoya_static/rover.obs "$SHARED"/geonet_0759_3040/07590920.05o \
  "$SHARED"/sept_3034/3034265G.21O "$SHARED"/longmont_walk/gnss_1730.obs "$SHARED"/sim_drive_a/rover.obs
make_seeds nav "$SHARED"/nagoya_static/base.nav "$SHARED"/geonet_0759_3040/07590920.05n \
  "$SHARED"/sept_3034/SEPT2650.21P "$SHARED"/longmont_walk/gnss_1730.nav
make_seeds ubx "$SHARED"/longmont_walk/gnss_1730.ubx
make_seeds compact_rinex "$SHARED"/hatanaka/*.21d "$SHARED"/hatanaka/*.crx
# RTCM 3 seeds: RTKLIB's str2str of the UBX log where it is installed (str2str does not stop at
# the end of a file input: timeout ends it once the few-second conversion is done).
mkdir -p "$BUILD/seeds"
if command -v str2str >/dev/null && [ -f "$SHARED/longmont_walk/gnss_1730.ubx" ]; then
  timeout 5 str2str -in "file://$SHARED/longmont_walk/gnss_1730.ubx#ubx" -out "file://$BUILD/seeds/walk.rtcm3#rtcm3" \
    -msg "1077,1097,1019,1042,1020,1046,1045" >/dev/null 2>&1 || true
fi
make_seeds rtcm3 "$BUILD/seeds/walk.rtcm3"
# NTRIP: a caster's answers (NTRIP 1, NTRIP 2 chunked, a source table, a refusal).
mkdir -p "$BUILD/seeds/ntrip"
printf 'ICY 200 OK\r\n\323\000\023data' >"$BUILD/seeds/ntrip/icy"
printf 'HTTP/1.1 200 OK\r\nNtrip-Version: Ntrip/2.0\r\nTransfer-Encoding: chunked\r\n\r\n5\r\nhello\r\n3;x=1\r\nabc\r\n0\r\n\r\n' >"$BUILD/seeds/ntrip/chunked"
printf 'SOURCETABLE 200 OK\r\nSTR;A;x\r\nENDSOURCETABLE\r\n' >"$BUILD/seeds/ntrip/table"
printf 'HTTP/1.0 401 Unauthorized\r\n\r\n' >"$BUILD/seeds/ntrip/refused"

status=0
mkdir -p "$BUILD/crashes"
for target in "${TARGETS[@]}"; do
  kind="${target#fuzz_}"; kind="${kind#rinex_}"  # obs, nav, compact_rinex
  corpus="$BUILD/corpus/$kind"
  mkdir -p "$corpus"
  log="$BUILD/$target.log"
  echo "fuzz: $target for ${SECONDS_PER_TARGET} s"
  if "$BUILD/tests/fuzz/$target" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 \
      -max_len=16384 -artifact_prefix="$BUILD/crashes/$target-" "$corpus" "$BUILD/seeds/$kind" >"$log" 2>&1; then
    echo "fuzz: $target: $(grep -Eo 'Done [0-9]+ runs' "$log" | tail -1 || echo 'done'), no crash"
  else
    echo "fuzz: $target FAILED (see $log; input in $BUILD/crashes/)" >&2
    tail -30 "$log" >&2
    status=1
  fi
done
exit $status
