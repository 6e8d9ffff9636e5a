#!/bin/sh
# One-shot check on a machine with a real GPU (issue #12 §4): builds, runs the tests that use the
# GPU, then the GPU benchmarks at the thesis's resolutions, and writes everything into ONE results
# file (default out/gpu-check.md) for bench/RESULTS.md. Budget: <= 8 minutes on a GPU.
#
#   scripts/gpu-check.sh [RESULTS.md]
#
# Resolutions: ch. 3 (trim, AA) 3840x2160 — the bench targets are square, so 2160 x 2160;
# ch. 4 (isosurfaces) 1024x1024; ch. 5 (OIT) 1024x1024; ch. 6 (warping) 1920x1080, with the
# Fig. 6.15 scaling (720p..4K) and the plots out/warp-grids.svg, out/warp-scaling.svg.
# Benchmarks that do not exist yet in this build (oit, warp, scale) are detected through
# `splinecast bench --help` and skipped with a line in the results.
#
# SC_GPU_CHECK_QUICK=1 is the reduced mode for machines without a GPU (Mesa llvmpipe): small
# sizes, one frame, five GPU unit tests, single-cell volumes only, so that the script itself is
# exercised here (it was, on llvmpipe: see the README). SC_GPU_CHECK_BUILD names the build folder.
# On a GPU the script warns when the renderer is llvmpipe (no NVIDIA EGL device found).
set -eu
cd "$(dirname "$0")/.."
results=${1:-out/gpu-check.md}
build=${SC_GPU_CHECK_BUILD:-build}
quick=${SC_GPU_CHECK_QUICK:-0}
mkdir -p "$(dirname "$results")"
start=$(date +%s)
log() { printf '%s\n' "$@" >> "$results"; }
elapsed() { echo $(( $(date +%s) - start )); }
# Runs a command with a time limit, its output fenced into the results; never stops the script.
run() {
    limit=$1; shift
    log "" "\`\`\`" "\$ $*"
    set +e
    timeout "$limit" "$@" >> "$results" 2>&1
    rc=$?
    set -e
    log "\`\`\`" "exit $rc after $(elapsed) s in total"
    [ "$rc" -eq 0 ] || failed=$((failed + 1))
}
failed=0
if [ "$quick" = 1 ]; then
    trim_size=64; aa_size=48; aa_ref=4; frames=1; iso_size=32x32; iso_cells=1; iso_grid=8x8; iso_limit=240
    tests='-R (gpu_context|surface_gpu|trim_gpu|silhouette|render_surface)'
else
    trim_size=2160; aa_size=1024; aa_ref=8; frames=9; iso_size=1024x1024; iso_cells=0; iso_grid=32x32; iso_limit=150
    tests='-R (gpu|render|stray|silhouette|crackfill|corpus_render|corpus_iso|bench)'
fi
logs=$(dirname "$results")
printf '# gpu-check %s\n\n' "$(date -u '+%Y-%m-%d %H:%M UTC')" > "$results"
log "machine: $(uname -n), $(nproc) cores; quick mode: $quick"
log "commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
if command -v nvidia-smi > /dev/null 2>&1; then
    log "nvidia-smi: $(nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>&1 | head -1)"
fi

cmake -S . -B "$build" > "$logs/gpu-check.cmake.log" 2>&1 || { log "configure failed:"; tail -20 "$logs/gpu-check.cmake.log" >> "$results"; exit 1; }
cmake --build "$build" -j"$(nproc)" > "$logs/gpu-check.build.log" 2>&1 || { log "build failed:"; tail -40 "$logs/gpu-check.build.log" >> "$results"; exit 1; }
log "built in $(elapsed) s"
sc=$build/splinecast
run 60 "$sc" info --gpu
if "$sc" info --gpu 2>&1 | grep -qi llvmpipe; then
    log "" "NOTE: the renderer is llvmpipe (software) — no NVIDIA EGL device was found; numbers below are not GPU numbers."
fi

log "" "## GPU tests"
# shellcheck disable=SC2086 # $tests is a list of ctest options
run 240 ctest --test-dir "$build" $tests --output-on-failure -j1

log "" "## Benchmarks"
run 120 "$sc" bench trim --gpu --size "$trim_size"
run 180 "$sc" bench aa --size "$aa_size" --reference "$aa_ref" --frames "$frames"
run "$iso_limit" "$sc" bench iso --size "$iso_size" --max-cells "$iso_cells" --grid-size "$iso_grid"
benches=$("$sc" bench --help 2>&1 || true)
for b in oit warp scale; do
    if printf '%s\n' "$benches" | grep -q "^  $b "; then
        case $b in
            oit) run 90 "$sc" bench oit --size 1024x1024 ;;
            warp) if [ "$quick" = 1 ]; then run 240 "$sc" bench warp --size 256x144 --tubes 100 --svg "$logs/warp"
                  else run 300 "$sc" bench warp --size 1920x1080 --scaling --svg "$logs/warp"; fi ;;
            scale) run 120 "$sc" bench scale ;;
        esac
    else
        log "" "bench $b: not in this build (splinecast bench --help), skipped"
    fi
done
log "" "total $(elapsed) s, $failed step(s) failed"
echo "gpu-check: $results ($failed failed step(s), $(elapsed) s)"
[ "$failed" -eq 0 ]
