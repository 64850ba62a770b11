#!/usr/bin/env bash
# Runs every benchmark binary built in the given build directory.
set -euo pipefail
build=${1:-build}
for b in "$build"/bench/bench_*; do
  [ -x "$b" ] || continue
  echo "== $b"
  "$b"
done
