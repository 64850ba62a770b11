# Sourced by bench_inspection.sh and ab_inspect.sh: their shared case, ~1 M simulated points of
# the NIST CTC-02 STEP part from one gantry view (600 mm, a 400-ray fan every 0.45 mm, sigma
# 0.025 mm, no outliers: 1.02 M points on 127 faces) and a +-0.3 mm tolerance file.
#   NistCaseSetup CADINSPECT_BIN MODEL: writes sensor.yaml, tolerances.yaml and (once) scan.ply
#   and truth.json into the current directory.
NistCaseSetup() {
  cat > sensor.yaml <<'EOS'
points_per_profile: 400
field_of_view_deg: 40
standoff_mm: 600
depth_of_field_mm: 900
profile_step_mm: 0.45
range_sigma_mm: 0.025
max_incidence_deg: 80
outlier_fraction: 0
table: false
EOS
  cat > tolerances.yaml <<'EOS'
units: mm
default: {lower: -0.3, upper: 0.3, min_coverage: 0.0, min_points: 10, required: false}
EOS
  [[ -f scan.ply ]] || "$1" simulate --cad "$2" --sensor sensor.yaml --seed 1 --out scan.ply --truth truth.json >/dev/null
}
