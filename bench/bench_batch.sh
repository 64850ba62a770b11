#!/usr/bin/env bash
# Batch overhead per part beyond `cadinspect inspect` (goal <= 0.1 s): the four demo scans
# inspected one `inspect` process each, against one `batch` of the same four rows (which also
# hashes the inputs and stores each inspection in SQLite), alternating A/B so that both see
# the same machine load. Prints the wall time of each run and the difference per part.
#   bench/bench_batch.sh [BUILD_DIR] [ROUNDS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:-$here/../build}" && pwd)
rounds=${2:-3}
bin=$build/app/cadinspect
demo=$here/../fixtures/demo
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export CADINSPECT_CACHE_DIR=$tmp/cache  # both sides use the model cache, warmed below
manifest=$tmp/manifest.csv
echo "serial,scan,cad,tolerances" >"$manifest"
for s in nominal bump dent noisy; do
  echo "$s,$demo/scan_$s.ply,$demo/demo_part.igs,$demo/tolerances.yaml" >>"$manifest"
done
inspect_all() {
  for s in nominal bump dent noisy; do
    "$bin" inspect --cad "$demo/demo_part.igs" --scan "$demo/scan_$s.ply" --tolerances "$demo/tolerances.yaml" \
      --out "$tmp/inspect/$s" --report csv,json >/dev/null 2>&1 || true
  done
}
batch_all() {
  rm -f "$tmp"/history.sqlite*
  "$bin" batch "$manifest" --out "$tmp/batch" --db "$tmp/history.sqlite" --report csv,json >/dev/null 2>&1 || true
}
now() { date +%s.%N; }
inspect_all  # warms the model cache and the page cache
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq 1 "$rounds"); do
  t0=$(now); inspect_all; t1=$(now); batch_all; t2=$(now)
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v r="$r" 'BEGIN {
    printf "round %d: 4 x inspect %.2f s, batch of 4 %.2f s, batch - inspect per part %+.3f s\n", r, b - a, c - b, ((c - b) - (b - a)) / 4 }'
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
