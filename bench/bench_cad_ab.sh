#!/usr/bin/env bash
# CAD reading and projection speed of two builds side by side, run alternately so that both see
# the same machine load (for changes to cad/):
#   1. a model's first read: `cadinspect info --json` on every IGES/STEP model of
#      ../shared/realdata with the model cache off, wall and CPU seconds per run;
#   2. bench_cad_queries' closest-point and NURBS projection benchmarks (NIST CTC-02), whose
#      per_core rate (items per process CPU-second) is the figure to compare under load;
#   3. the new build's projection on faces left to OpenCASCADE's evaluation (BM_*OcctPath).
#   bench/bench_cad_ab.sh OLD_BUILD_DIR NEW_BUILD_DIR [ROUNDS]
# Each build dir holds app/cadinspect and bench/bench_cad_queries.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
old=$(cd "$1" && pwd)
new=$(cd "$2" && pwd)
rounds=${3:-3}
shared=${CADINSPECT_SHARED_DIR:-$here/../../shared}
export CADINSPECT_CACHE_DIR=off
echo "load: $(uptime | sed 's/.*load average/load average/')"
models=$(find "$shared/realdata" \( -name '*.stp' -o -name '*.step' -o -name '*.igs' -o -name '*.iges' \) | sort)
for round in $(seq "$rounds"); do
  for model in $models; do
    for build in "$old" "$new"; do
      /usr/bin/time -f "read $(basename "$model") $([[ $build == "$old" ]] && echo old || echo new): %e s wall, %U s user, %S s sys" \
        "$build/app/cadinspect" info "$model" --json >/dev/null
    done
  done
done
filter='ClosestPointBatch|ProjectAfterSeed/|ProjectAfterSeedOneThread|ProjectEndToEnd/'
for round in $(seq "$rounds"); do
  for build in "$old" "$new"; do
    echo "== bench_cad_queries $([[ $build == "$old" ]] && echo old || echo new), round $round"
    "$build/bench/bench_cad_queries" --benchmark_filter="$filter" 2>/dev/null | grep -E '^BM_'
  done
done
echo "== bench_cad_queries new, faces on the OpenCASCADE path"
"$new/bench/bench_cad_queries" --benchmark_filter='OcctPath' 2>/dev/null | grep -E '^BM_'
echo "load: $(uptime | sed 's/.*load average/load average/')"
