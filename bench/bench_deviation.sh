#!/usr/bin/env bash
# End-to-end `cadinspect deviation`: signed distance of ~1 M simulated points of the
# NIST CTC-02 STEP part (664 faces, ../shared/realdata) to its exact faces, reading the STEP
# and the scan included, dev.csv written. Goal: >= 1.5 M points/s on 2 cores.
# Runs three times: first with an empty model cache (WORK_DIR/model-cache: the STEP file is
# parsed and meshed by OpenCASCADE), then twice loading the model from it (cad/model_cache.h,
# what every run after a model's first is). Prints, per run, the command's own stage times
# (read CAD, scan, index, project, write), wall time, CPU time, peak RSS and points per second
# of wall time.
#   bench/bench_deviation.sh [BUILD_DIR] [WORK_DIR]
# WORK_DIR/scan.ply is the scan bench_inspection.sh simulates (one gantry view, 1.02 M
# points); when it is missing, bench_inspection.sh is run once first to make it.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-$here/../build}" && pwd)
work=${2:-$(mktemp -d)}
model=${CADINSPECT_SHARED_DIR:-$here/../../shared}/realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp
[[ -f "$model" ]] || { echo "bench_deviation: $model not found: nothing to run" >&2; exit 0; }
if [[ ! -f "$work/scan.ply" ]]; then  # bench_inspection.sh simulates it (and runs inspect once)
  echo "bench_deviation: simulating $work/scan.ply with bench_inspection.sh" >&2
  "$here/bench_inspection.sh" "$build" "$work" >/dev/null
fi
cd "$work"
export CADINSPECT_CACHE_DIR=$work/model-cache
rm -rf "$CADINSPECT_CACHE_DIR"
echo "load: $(uptime | sed 's/.*load average/load average/')"
# Each run writes a fresh dev.csv: replacing the previous run's 72 MB file would add the
# kernel's release of its cached pages (30-80 ms in rename) to the command's time.
for run in 1 2 3; do
  rm -f dev.csv
  /usr/bin/time -f "%e %U %S %M" -o deviation.time \
    "$build/app/cadinspect" deviation --cad "$model" --scan scan.ply --out dev.csv >deviation.out 2>deviation.err
  read -r wall user sys rss <deviation.time
  points=$(sed -n 's/^deviation: \([0-9]*\) points.*/\1/p' deviation.out)
  echo "run $run: $(sed -n 's/.*mm; \(read CAD.*\) s -> .*/\1 s/p' deviation.out)"
  awk -v w="$wall" -v u="$user" -v s="$sys" -v m="$rss" -v n="$points" 'BEGIN {
    printf "  %s points, %.2f s wall, %.2f s CPU (user + sys), peak RSS %.0f MB: %.2f M points/s\n",
           n, w, u + s, m / 1024, n / w / 1e6 }'
done
echo "load: $(uptime | sed 's/.*load average/load average/'); dev.csv: $(grep -c '' dev.csv) lines; work dir $work"
