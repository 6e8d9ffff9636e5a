#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, ASan+UBSan; CMake option SC_FUZZ), replays the committed
# regressions of tests/fuzz-regressions/<target>/ through each, then fuzzes each target for
# --seconds from a seed corpus copied into a temporary directory at run time (never committed):
# files of ../shared/data and samples/, VTU files written by the project's own writer, a camera.
#   scripts/fuzz.sh [--seconds N] [--runs R] [--timeout T] [--jobs J] [--build DIR] [--keep DIR] [--seed S]
#                   [--fast] [TARGET...]
# --runs stops a target after R executions (or --seconds, whichever comes first); --timeout is
# libFuzzer's per-input limit in wall-clock seconds (default 10; raise it on a loaded machine).
# --fast builds without ASan/UBSan (coverage only, build-fuzz-fast/ unless --build): several times
# the executions per second, for the long runs of bench/RESULTS.md; replay what it finds here.
# --seed fixes libFuzzer's random seed (make test uses one, so a CI run replays a mutation sequence
# the project has run before: a finding there is reproducible, not luck); default: a new seed each run.
# Exit status: 0 all clean, 1 a crash/hang/sanitizer report (the input is saved under the
# --keep directory, default build-fuzz/artifacts, to be added to tests/fuzz-regressions/),
# 77 skipped (no clang with libFuzzer: apt-get install clang). Final libFuzzer statistics
# (executions, coverage) are printed per target.
set -uo pipefail

SECONDS_PER=20 RUNS=-1 TIMEOUT=10 JOBS=2 BUILD="" KEEP="" SEED=0 SANITIZE=ON TARGETS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) SECONDS_PER="$2"; shift 2 ;;
    --jobs) JOBS="$2"; shift 2 ;;
    --build) BUILD="$2"; shift 2 ;;
    --keep) KEEP="$2"; shift 2 ;;
    --seed) SEED="$2"; shift 2 ;;
    --runs) RUNS="$2"; shift 2 ;;
    --timeout) TIMEOUT="$2"; shift 2 ;;
    --fast) SANITIZE=OFF; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) TARGETS+=("$1"); shift ;;
  esac
done
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(iges step gismo vtu stl camera material scene)
[ -z "$BUILD" ] && { [ $SANITIZE = ON ] && BUILD=build-fuzz || BUILD=build-fuzz-fast; }
KEEP="${KEEP:-$BUILD/artifacts}"
DATA="${SC_DATA_DIR:-../shared/data}"

# libFuzzer ships with Debian's clang (libclang-rt); a probe compile proves it links.
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
echo 'int LLVMFuzzerTestOneInput(const char *d, unsigned long n) { (void)d; (void)n; return 0; }' >"$probe/p.c"
if ! command -v clang >/dev/null 2>&1 || ! clang -fsanitize=fuzzer,address,undefined "$probe/p.c" -o "$probe/p" 2>/dev/null; then
  echo "SKIP: fuzzing needs clang with libFuzzer (Debian: apt-get install clang); harnesses not run"
  exit 77
fi

cmake -S . -B "$BUILD" -DCMAKE_C_COMPILER=clang -DSC_FUZZ=ON -DSC_FUZZ_SANITIZE=$SANITIZE -DSC_WERROR=OFF -DSC_SANITIZE=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$probe/cmake.log" 2>&1 || { cat "$probe/cmake.log"; exit 1; }
cmake --build "$BUILD" -j "$JOBS" --target $(printf 'fuzz_%s ' "${TARGETS[@]}") >"$probe/build.log" 2>&1 ||
  { tail -50 "$probe/build.log"; exit 1; }
mkdir -p "$KEEP"

# Seed corpus of one target into directory $2.
seed() {
  local t="$1" dir="$2"
  mkdir -p "$dir"
  case "$t" in
    iges) cp "$DATA"/iges/*.ig* samples/*.igs tests/fuzz-regressions/iges/* "$dir"/ 2>/dev/null ;;
    step) ls "$DATA"/step/*.st* 2>/dev/null | head -64 | xargs -r cp -t "$dir" ;;
    gismo) cp "$DATA"/volumes/*.xml samples/*.xml "$dir"/ 2>/dev/null ;;
    vtu)
      local cli="${SC_BIN_DIR:-build}/splinecast"
      if [ -x "$cli" ]; then
        "$cli" volume add-field samples/beam_stress.xml "$dir/ascii.vtu" --name f --expr x >/dev/null 2>&1
        "$cli" volume add-field "$DATA/volumes/cube.xml" "$dir/binary.vtu" --name f --expr "x*y" --binary >/dev/null 2>&1
      fi ;;
    stl)
      cp "$DATA"/meshes/shape.stl "$dir"/ 2>/dev/null
      printf 'solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n' >"$dir/tri.stl" ;;
    camera)
      printf '{"eye":[1,2,3],"target":[0,0,0],"up":[0,0,1],"fov_y_deg":40,"near":0.1,"far":100,"width":64,"height":48}\n' >"$dir/cam.json"
      printf '{"camera":{"eye":[0,0,5],"target":[0,0,0]}}\n' >"$dir/sidecar.json" ;;
    material) cp materials/*.json "$dir"/ 2>/dev/null ;;
    scene) cp samples/scenes/*.json "$dir"/ 2>/dev/null ;;
  esac
  find "$dir" -type f -size +4M -delete # libFuzzer reads each seed whole
}

# Inputs stay small so that each run is fast (a whole corpus IGES import takes ~0.5 s); longer
# seeds are cut to this length when loaded.
max_len() {
  case "$1" in iges) echo 8192 ;; camera | material | scene) echo 4096 ;; *) echo 16384 ;; esac
}

run_one() {
  local t="$1" bin="$BUILD/fuzz_$1" work
  work=$(mktemp -d)
  local rc=0
  local regress=()
  [ -d tests/fuzz-regressions/"$t" ] && regress=(tests/fuzz-regressions/"$t"/*)
  if [ ${#regress[@]} -gt 0 ]; then
    # 10 s of CPU time per input, not of the wall clock: a loaded machine stretches the same work
    # many times over (the slowest input, 1.5 s of CPU, took 18 s wall at load 18 on 2 cores).
    (ulimit -t $((10 * ${#regress[@]})) && exec "$bin" -timeout=0 -rss_limit_mb=2048 "${regress[@]}") \
      >"$work/replay.log" 2>&1 ||
      { echo "[$t] REGRESSION FAILED"; tail -30 "$work/replay.log"; rc=1; }
  fi
  seed "$t" "$work/corpus"
  "$bin" "$work/corpus" -seed="$SEED" -runs="$RUNS" -max_total_time="$SECONDS_PER" -timeout="$TIMEOUT" -rss_limit_mb=2048 -max_len="$(max_len "$t")" \
    -print_final_stats=1 -artifact_prefix="$KEEP/$t-" -close_fd_mask=1 >"$work/fuzz.log" 2>&1 ||
    { echo "[$t] FOUND A PROBLEM (input saved under $KEEP/$t-*)"; grep -A25 -m1 "ERROR\|timeout\|deadly" "$work/fuzz.log"; rc=1; }
  local execs cov ft
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log")
  cov=$(grep -o 'cov: [0-9]*' "$work/fuzz.log" | tail -1 | cut -d' ' -f2)
  ft=$(grep -o 'ft: [0-9]*' "$work/fuzz.log" | tail -1 | cut -d' ' -f2)
  echo "[$t] ${SECONDS_PER}s: ${execs:-?} executions, cov ${cov:-?}, ft ${ft:-?}, regressions ${#regress[@]}, $([ $rc -eq 0 ] && echo clean || echo FAILED)"
  rm -rf "$work"
  return $rc
}

status=0
running=0
pids=()
for t in "${TARGETS[@]}"; do
  run_one "$t" &
  pids+=($!)
  running=$((running + 1))
  if [ $running -ge "$JOBS" ]; then
    wait -n || status=1
    running=$((running - 1))
  fi
done
while [ $running -gt 0 ]; do
  wait -n || status=1
  running=$((running - 1))
done
exit $status
