#!/usr/bin/env bash
# A/B timing of two cadinspect executables on bench_inspection.sh's case: `cadinspect inspect`
# of ~1 M simulated points of the NIST CTC-02 STEP part, model cached, a fresh output directory
# per run, the two executables alternating so both see the same load.
#   bench/ab_inspect.sh OLD_BIN NEW_BIN [ROUNDS=5] [WORK_DIR]
# Prints per run: wall, user and sys seconds, CPU (user + sys), peak RSS, minor page faults
# and the 1-minute load average at its start; then each executable's median wall and CPU.
set -euo pipefail
old=$(readlink -f "$1"); new=$(readlink -f "$2"); rounds=${3:-5}
here=$(cd "$(dirname "$0")" && pwd)
work=${4:-$(mktemp -d)}
shared=${CADINSPECT_SHARED_DIR:-$here/../../shared}
model=$shared/realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp
[[ -f $model ]] || { echo "ab_inspect: $model not found (../shared/realdata absent): nothing to run" >&2; exit 0; }
mkdir -p "$work"; cd "$work"
export CADINSPECT_CACHE_DIR=$work/model-cache
source "$here/nist_case.sh"
NistCaseSetup "$new" "$model"
run() {  # label executable
  rm -rf result
  local load; load=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -f "%e %U %S %M %R" -o time.txt "$2" inspect --cad "$model" --scan scan.ply \
    --tolerances tolerances.yaml --out result --report csv,json >/dev/null 2>&1 || true
  local wall user sys rss faults
  read -r wall user sys rss faults < time.txt
  local cpu; cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN {printf "%.2f", u + s}')
  echo "$1 wall $wall user $user sys $sys cpu $cpu rss_kb $rss minor_faults $faults load $load"
  echo "$wall $cpu" >> "$1.times"
}
median() { sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
run old "$old" >/dev/null; run new "$new" >/dev/null  # each executable's model cache entry
rm -f old.times new.times
for ((i = 0; i < rounds; ++i)); do run old "$old"; run new "$new"; done
for b in old new; do
  echo "$b median wall $(cut -d' ' -f1 $b.times | median) s, CPU $(cut -d' ' -f2 $b.times | median) s"
done
