#pragma once
// Tolerance specification: a default deviation band, per-face bands, form and
// size tolerances, coverage requirements, the outlier distance and the gating policy. Read
// from YAML (JSON accepted: it is parsed as YAML flow style). Every value is held in mm.
//
//   units: mm                 # mm | cm | m | in: unit of every length in the file
//   name: "bracket rev B"     # optional; default: the file name; one line, <= 256 bytes
//   outlier_distance: 1.0     # |deviation| beyond this is an outlier (paper Fig. 7 counts)
//   default:                  # every face not listed; each face entry may override any key
//     lower: -0.1             # band, lower < upper (asymmetric allowed)
//     upper: 0.1
//     inspect: true           # false: the face is not inspected at all
//     required: true          # false: too little coverage is reported but does not gate
//     min_coverage: 0.3       # fraction of the face area that must be covered, [0, 1]
//     min_points: 30          # fewest labelled non-outlier points
//     max_out_of_band_fraction: 0   # fraction of non-outliers allowed outside the band
//   faces:
//     - id: 3                 # or  name: "boss top"
//       lower: -0.05
//       upper: 0.02
//       flatness: 0.03        # also cylindricity, circularity, sphericity, profile (zone widths)
//       size: {nominal: 10.0, lower: -0.02, upper: 0.02}   # radius; nominal default: CAD's
//     - id: 7
//       inspect: false
//   alignment:                # optional: fit the pose on these faces only (a datum
//     faces: [1, 4, 5]        #   alignment); the others are measured against it
//   gating:
//     require_reliable_registration: true
//     fail_overrides_inconclusive: true
//     form_errors: removable  # removable | strict (strict: any form/size violation is FAIL)
//
// Errors (unknown keys, keys given twice, unknown faces, lower >= upper, negative tolerances,
// names longer than kMaxSpecNameBytes) name the file, line and key and have
// StatusCode::kInvalidArgument (exit 2): nothing is run.

#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "common/units.h"

namespace cadinspect {

struct CadModel;

// Longest `name:` (of the spec or a face entry), bytes.
inline constexpr size_t kMaxSpecNameBytes = 256;

// Form tolerances: widths of the tolerance zone, mm (absent: not checked).
struct FormTolerances {
  std::optional<double> flatness_mm;
  std::optional<double> cylindricity_mm;
  std::optional<double> circularity_mm;  // checked as the form zone of the fitted circle/cylinder/cone
  std::optional<double> sphericity_mm;
  std::optional<double> profile_mm;      // surface profile: width of the zone about nominal
  bool any() const { return flatness_mm || cylindricity_mm || circularity_mm || sphericity_mm || profile_mm; }
};

// Size of a cylinder, sphere or cone face: its fitted radius (cone: at the fit's reference).
struct SizeTolerance {
  std::optional<double> nominal_mm;  // absent: the CAD primitive's radius
  double lower_mm = 0.0;             // allowed radius - nominal, lower < upper
  double upper_mm = 0.0;
};

// The effective tolerance of one face.
struct FaceTolerance {
  int id = 0;            // selector: 1-based CAD face id (0: selected by name)
  std::string name;      // selector: face name in the CAD file
  bool inspect = true;   // false: skipped (verdict NOT_INSPECTED)
  bool required = true;  // under min_points / min_coverage: gates INCONCLUSIVE only if required
  double lower_mm = -0.1;  // deviation band, mm: lower_mm < upper_mm
  double upper_mm = 0.1;
  FormTolerances form;
  std::optional<SizeTolerance> size;
  double min_coverage = 0.3;  // fraction of face area covered by labelled points, [0, 1]
  int min_points = 30;        // fewest non-outlier points for a verdict
  double max_out_of_band_fraction = 0.0;  // of non-outliers, [0, 1)
};

enum class FormErrorPolicy {
  kRemovable,  // a form/size violation with no missing material is REWORK (material can go)
  kStrict,     // any form or size violation is FAIL
};
const char* ToString(FormErrorPolicy policy);  // "removable", "strict"
bool FromString(const std::string& text, FormErrorPolicy* policy);

struct GatingPolicy {
  // An unreliable registration (any RegistrationFlag) makes the part INCONCLUSIVE.
  bool require_reliable_registration = true;
  // A FAIL face fails the part even when another required face is INCONCLUSIVE.
  bool fail_overrides_inconclusive = true;
  FormErrorPolicy form_errors = FormErrorPolicy::kRemovable;
};

struct ToleranceSpec {
  std::string source;   // file it was read from ("" when built in code)
  std::string name;     // `name:` or the file name
  LengthUnit units = LengthUnit::kMillimetre;  // unit the file was written in (values are mm)
  double outlier_distance_mm = 1.0;  // |deviation| beyond this: outlier, excluded from stats
  FaceTolerance defaults;            // id/name unused
  std::vector<FaceTolerance> faces;  // explicit entries, in file order
  GatingPolicy gating;
  // `alignment: {faces: [ids]}`: the pose is fitted on these CAD faces only (1-based ids, as a
  // datum alignment is); the other faces are measured, not aligned on. Empty: every face.
  std::vector<int> alignment_face_ids;

  // Structural validity of values (bands ordered, fractions in range); message names the key.
  bool Check(std::string* error) const;
  // The effective tolerance of every face of model (index face_id - 1): defaults overridden
  // by the matching entry. Entries naming no face of the model, or two entries for one face,
  // are kInvalidArgument naming the entry.
  Status Resolve(const CadModel& model, std::vector<FaceTolerance>* per_face) const;
};

// Parses YAML or JSON text; source_name prefixes messages. kInvalidArgument on any error.
Status ParseToleranceSpec(const std::string& text, const std::string& source_name, ToleranceSpec* spec);
// Reads path (kInvalidInput when unreadable, kInvalidArgument when invalid).
Status LoadToleranceSpec(const std::string& path, ToleranceSpec* spec);
// YAML that ParseToleranceSpec reads back to the same spec (values in mm).
std::string ToleranceSpecToYaml(const ToleranceSpec& spec);

}  // namespace cadinspect
