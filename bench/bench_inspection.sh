#!/usr/bin/env bash
# End-to-end `cadinspect inspect`: ~1 M simulated points (sigma 0.025 mm, no
# outliers) of the NIST CTC-02 STEP part (664 faces: B-splines, cylinders, planes, cones; from
# ../shared/realdata), without PDF. Target: <= 5 s wall on 2 cores, peak memory <= 1.5 GB.
# Prints the wall time and peak RSS (/usr/bin/time -v) and the per-stage times that
# `cadinspect inspect` logs, for a first run that reads the STEP file with OpenCASCADE (model
# cache WORK_DIR/model-cache emptied) and a second that loads it from the cache (cad/model_cache.h).
#   bench/bench_inspection.sh [BUILD_DIR] [WORK_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-$here/../build}" && pwd)
work=${2:-$(mktemp -d)}
bin=$build/app/cadinspect
shared=${CADINSPECT_SHARED_DIR:-$here/../../shared}
model=$shared/realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp
if [[ ! -f "$model" ]]; then
  echo "bench_inspection: $model not found (../shared/realdata absent): nothing to run" >&2
  exit 0
fi
mkdir -p "$work"
cd "$work"
export CADINSPECT_CACHE_DIR=$work/model-cache
source "$here/nist_case.sh"
NistCaseSetup "$bin" "$model"
# Each run writes a fresh result directory, as inspecting a new part does: replacing a previous
# run's 160 MB points.csv would add the kernel's release of its cached pages (30-80 ms).
for run in cold warm; do
  [[ $run == cold ]] && rm -rf "$CADINSPECT_CACHE_DIR"
  rm -rf result
  set +e
  /usr/bin/time -v "$bin" inspect --cad "$model" --scan scan.ply --tolerances tolerances.yaml --out result --report csv,json \
    >inspect.out 2>inspect.err
  code=$?
  set -e
  echo "$run model cache: exit code $code ($(grep '^verdict:' inspect.out))"
  grep -E "^\[I\] times:" inspect.err | sed 's/^\[I\] /  stages: /'
  grep -E "Elapsed \(wall clock\)|Maximum resident set size|User time|System time|Percent of CPU" inspect.err | sed 's/^\t/  /'
done
echo "points: $(grep -c '' result/points.csv) rows in points.csv; work dir $work"
