#!/usr/bin/env bash
# Defect-aware registration on real models: for each model of ../shared/realdata below, the
# three faces carrying the most points of a nominal simulated scan are, one at a time, offset
# by -0.3, +0.3 and -1 mm (10 % clutter); `cadinspect inspect` (coarse alignment from the
# sensor frame, as a user runs it) must leave that face alone out of the alignment, call it
# FAIL (deficit) or REWORK (excess) and every other measured face PASS, with the pose within
# 3 reported sigma of the truth (errors at the covariance centre).
# The sensor is the demo's scaled to the part, as a user sets one up: every length of it
# (standoff, depth of field, baseline, profile step, margins, speckle and multipath reach) by
# the CAD's bounding-box diagonal over the demo part's, so that every model gets about as many
# points as the demo part; its noise (the sensor class) and the tolerance band stay. The demo's
# clamps belong to the demo part and are left out; the table still returns clutter.
# A face carrying more than half the points near the surface is beyond any estimator's
# breakdown: the high-breakdown stage takes the majority as the reference, so the right answer
# there is "the pose follows the majority": that face is not left out of the alignment, and
# the part is not PASS (the rest of the part then shows the offset, with the opposite sign).
# Each row: ok (right), FLAG (part INCONCLUSIVE, no good face called off: not found, but not
# a wrong answer) or BAD (a wrong verdict).
#   bench/bench_defect_alignment.sh BUILD_DIR [OUT_DIR]
# Prints one row per case and a summary; needs python3 (no modules beyond the standard ones).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:?usage: bench_defect_alignment.sh BUILD_DIR [OUT_DIR]}" && pwd)
out=${2:-/tmp/bench_defect_alignment}
bin=$build/app/cadinspect
shared=$here/../../shared/realdata
demo=$here/../fixtures/demo
mkdir -p "$out"
# The CAD's bounding-box diagonal, mm, from `cadinspect info --json`.
diagonal() {
  "$bin" info --json "$1" 2>/dev/null | python3 -c '
import json, math, sys
b = json.load(sys.stdin)["bbox_mm"]
print(math.dist(b[0], b[1]))'
}
# The demo sensor with every length scaled by $2, clamps left out, written to $1.
scaled_sensor() {
  python3 - "$demo/sensor.yaml" "$1" "$2" <<'EOF'
import re, sys
src, dst, k = sys.argv[1], sys.argv[2], float(sys.argv[3])
lengths = {"standoff_mm", "depth_of_field_mm", "baseline_mm", "profile_step_mm", "scan_margin_mm",
           "speckle_min_mm", "speckle_max_mm", "multipath_max_distance_mm"}
out, skip = [], False
for line in open(src):
    m = re.match(r"^(\w+):\s*([-0-9.eE+]+)\s*$", line)
    if line.startswith("#"):
        continue
    if line.startswith("clamps:"):
        skip = True
        continue
    if skip and (line.startswith(" ") or line.startswith("#") or not line.strip()):
        continue
    skip = False
    if m and m.group(1) in lengths:
        line = f"{m.group(1)}: {float(m.group(2)) * k:.6g}\n"
    out.append(line)
open(dst, "w").write("".join(out))
EOF
}
demo_diagonal=$(diagonal "$demo/demo_part.igs")
cat > "$out/tolerances.yaml" <<'EOF'
units: mm
name: "defect alignment bench"
outlier_distance: 2.0
default: {lower: -0.15, upper: 0.15, min_coverage: 0.0, min_points: 30}
EOF
models=(occt-deflector-iges/occ22470_DEFLETTORE.igs occt-linkrods-step/linkrods.step
        asi-turbine-blade-iges/blade.igs)
pose=10,-5,0,3,-2,30
seed=100
for m in "${models[@]}"; do
  cad=$shared/$m
  name=$(basename "$m" | cut -d. -f1)
  sensor=$out/$name-sensor.yaml
  scaled_sensor "$sensor" "$(python3 -c "print($(diagonal "$cad") / $demo_diagonal)")"
  "$bin" simulate --cad "$cad" --sensor "$sensor" --pose $pose --seed 1 --out "$out/$name-nominal.ply" \
    --truth "$out/$name-nominal.json" >/dev/null
  faces=$(python3 - "$out/$name-nominal.csv" <<'EOF'
import csv, collections, sys
c = collections.Counter(r["face_id"] for r in csv.DictReader(open(sys.argv[1])) if r["kind"] == "surface")
total = sum(c.values())
print(" ".join(f"{f}:{n / total:.3f}" for f, n in c.most_common(3)))
EOF
)
  for entry in $faces; do
    face=${entry%%:*}
    share=${entry##*:}
    for offset in -0.3 0.3 -1.0; do
      seed=$((seed + 1))
      case=$out/$name-f$face-o$offset
      printf 'defects:\n  - {face: %s, type: offset, offset_mm: %s}\n' "$face" "$offset" > "$case.yaml"
      "$bin" simulate --cad "$cad" --sensor "$sensor" --pose $pose --seed $seed --outlier-fraction 0.1 \
        --defects "$case.yaml" --out "$case.ply" --truth "$case.json" >/dev/null
      start=$(date +%s%N)
      "$bin" inspect --cad "$cad" --scan "$case.ply" --tolerances "$out/tolerances.yaml" --out "$case" \
        --report json >/dev/null 2>&1 || true
      seconds=$(( ($(date +%s%N) - start) / 1000000 ))
      python3 - "$case.json" "$case/result.json" "$name" "$face" "$share" "$offset" "$seconds" <<'EOF'
import json, math, sys
truth_path, result_path, name, face, share, offset, seconds = sys.argv[1:]
face = int(face)
def matrix(x):
    return [list(map(float, r)) for r in (x if len(x) == 4 else [x[0:4], x[4:8], x[8:12], x[12:16]])]
def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]
def inverse(a):
    r = [[a[j][i] for j in range(3)] for i in range(3)]
    t = [-sum(r[i][k] * a[k][3] for k in range(3)) for i in range(3)]
    return [r[0] + [t[0]], r[1] + [t[1]], r[2] + [t[2]], [0, 0, 0, 1]]
truth = matrix(json.load(open(truth_path))["cad_from_scan"])
result = json.load(open(result_path))
reg = result["registration"]
d = mul(matrix(reg["cad_from_scan"]), inverse(truth))
angle = math.degrees(math.acos(max(-1.0, min(1.0, (d[0][0] + d[1][1] + d[2][2] - 1) / 2))))
c = reg["covariance_centre_in_cad"]
shift = math.sqrt(sum((sum(d[i][k] * c[k] for k in range(3)) + d[i][3] - c[i]) ** 2 for i in range(3)))
rot_sigmas = angle / reg["rotation_sigma_deg"] if reg["rotation_sigma_deg"] else float("inf")
trans_sigmas = shift / reg["translation_sigma_mm"] if reg["translation_sigma_mm"] else float("inf")
excluded = [e["face_id"] for e in reg["excluded_from_alignment"]]
verdicts = {f["id"]: f["verdict"] for f in result["faces"]}
want = "FAIL" if float(offset) < 0 else "REWORK"
others = [f"{i}:{v}" for i, v in verdicts.items() if i != face and v not in ("PASS", "INCONCLUSIVE", "NOT_INSPECTED")]
majority = float(share) > 0.5
if majority:
    right = face not in excluded and result["verdict"] != "PASS"
else:
    right = (reg["reliable"] and excluded == [face] and verdicts.get(face) == want and not others
             and rot_sigmas <= 3 and trans_sigmas <= 3)
flagged = not right and result["verdict"] == "INCONCLUSIVE" and not others
tag = "ok  " if right else "FLAG" if flagged else "BAD "
flags = ",".join(reg["flags"]) or "-"
print(f"{tag} {name:20s} face {face:3d} ({float(share) * 100:4.1f} %) {float(offset):+.1f} mm: "
      f"face {verdicts.get(face)}, others off {others or '-'}, excluded {excluded}, "
      f"error {rot_sigmas:.1f} / {trans_sigmas:.1f} sigma, flags {flags}, part {result['verdict']}"
      f"{' (majority face: pose follows it)' if majority else ''}, {float(seconds) / 1000:.1f} s")
EOF
    done
  done
done | tee "$out/summary.txt"
echo "$(grep -c '^ok' "$out/summary.txt") of $(wc -l < "$out/summary.txt") cases right," \
  "$(grep -c '^FLAG' "$out/summary.txt") flagged (INCONCLUSIVE), $(grep -c '^BAD' "$out/summary.txt") wrong;" \
  "mean $(awk -F', ' '{t += $NF + 0} END {printf "%.1f", t / NR}' "$out/summary.txt") s per case; files in $out"
