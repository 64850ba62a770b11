#!/usr/bin/env bash
# Runs one libFuzzer target for $CADINSPECT_FUZZ_SECONDS (default 40) from its seeds, keeping new
# inputs in its corpus; a finding (crash, leak, sanitizer report, broken contract, time-out)
# is written under findings/ and fails the run. CTest calls it (fuzz/CMakeLists.txt):
#   run_fuzzer.sh TARGET DICT CORPUS_DIR SEED_DIR FINDINGS_PREFIX
# Reproduce a finding: TARGET FINDINGS_PREFIXcrash-<hash>
set -euo pipefail
target=$1 dict=$2 corpus=$3 seeds=$4 findings=$5
mkdir -p "$corpus" "$(dirname "$findings")"
# -seed fixed: the same build explores the same inputs first; -timeout: one input may take at
# most 25 s (a hang is a finding); -rss_limit_mb: a memory blow-up is one.
exec "$target" -max_total_time="${CADINSPECT_FUZZ_SECONDS:-40}" -seed=1 -timeout=25 -rss_limit_mb=2560 \
  -dict="$dict" -print_final_stats=1 -artifact_prefix="$findings" "$corpus" "$seeds"
