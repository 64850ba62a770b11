#pragma once
// Defects injected into a simulated part (defects.yaml): each one displaces one CAD face
// along its outward normal by a field d(p), mm (+ = excess material, DESIGN.md sign).

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cad/cad_model.h"
#include "common/status.h"

namespace cadinspect {

enum class DefectType {
  kBump,      // smooth local bump: d = +height * (1 + cos(pi r / R)) / 2 for r < R
  kDent,      // the same profile inwards (depth > 0 given, d negative)
  kOffset,    // constant d over the face (face too thick > 0 / too thin < 0)
  kFlatness,  // plane bowed: d = f * (1 - (r / R_face)^2), peak-to-valley |f|
  kRadius,    // cylinder radius changed by delta: d = delta * (outward . radial)
  kTaper,     // cylinder radius changing linearly along the axis: -amount/2 .. +amount/2 end to end
  kPocket,    // missing material: flat bottom of depth D within R, raised-cosine wall of width W
};
const char* ToString(DefectType type);  // "bump", "dent", "offset", "flatness", "radius", "taper", "pocket"
bool FromString(const std::string& text, DefectType* type);

struct Defect {
  // 1-based CAD face id the defect lies on.
  int face_id = 0;
  DefectType type = DefectType::kBump;
  // Signed displacement along the outward normal at the defect's peak, mm: bump > 0, dent < 0,
  // offset any sign != 0, flatness any sign != 0 (+ bows out), radius: radius change, taper:
  // radius change from the axial start to the end of the face (+: growing along the axis;
  // unchanged at the face's axial middle), pocket < 0 (YAML gives depth_mm > 0).
  double amount_mm = 0.0;
  // Bump/dent: radius of the affected disc; pocket: radius of its flat bottom, mm, > 0.
  double radius_mm = 0.0;
  // Pocket: width of the wall ramp outside radius_mm, mm, > 0.
  double wall_mm = 0.5;
  // Bump/dent/pocket centre in CAD coordinates, mm, moved to the nearest point of the face's
  // tessellation (it must lie within the defect's reach of the face); absent: the point of
  // the face nearest to its area centroid.
  std::optional<Eigen::Vector3d> center_mm;
};

struct DefectSpec {
  std::vector<Defect> defects;
  // Structural validity (signs, radii, types); the message names the defect index and field.
  bool Check(std::string* error) const;
};

// The most defects a spec may hold by default: every simulated ray on a face evaluates each of
// that face's defects, so the count bounds the simulation's work.
inline constexpr int kMaxDefects = 1000;

// Parses defects YAML:
//   defects:
//     - {face: 7, type: bump, height_mm: 0.3, radius_mm: 8, center_mm: [x, y, z]}
//     - {face: 3, type: dent, depth_mm: 0.3, radius_mm: 8}
//     - {face: 5, type: offset, offset_mm: -0.1}
//     - {face: 1, type: flatness, flatness_mm: 0.05}
//     - {face: 9, type: radius, delta_radius_mm: 0.02}
//     - {face: 9, type: taper, taper_mm: 0.02}
//     - {face: 1, type: pocket, depth_mm: 1.0, radius_mm: 4, wall_mm: 0.5}
// Unknown keys, keys given twice, missing keys, wrong signs and more than max_defects entries
// are kInvalidInput naming the key and the source.
Status ParseDefectSpec(const std::string& yaml_text, const std::string& source_name, DefectSpec* spec,
                       int max_defects = kMaxDefects);
Status LoadDefectSpec(const std::string& path, DefectSpec* spec, int max_defects = kMaxDefects);
// YAML text that ParseDefectSpec reads back to the same spec.
std::string DefectSpecToYaml(const DefectSpec& spec);

// The displacement field of a spec on one model: d(face, p) at a point of the nominal face.
class DefectField {
 public:
  // Checks the spec against the model (face ids exist, form defects on the right surface type:
  // flatness needs a plane, radius/taper a cylinder with a known primitive) and precomputes face
  // centroids and extents from the tessellation. kInvalidInput naming the face and the
  // allowed range on failure. The model must outlive the field.
  static Status Build(const DefectSpec& spec, const CadModel& model, DefectField* field);

  // Displacement along the outward normal, mm, at a point p on the nominal face face_id (CAD
  // frame); 0 on faces without defects.
  double Displacement(int face_id, const Eigen::Vector3d& p_in_cad) const;
  // True when some defect lies on face_id.
  bool Affects(int face_id) const;
  // Largest |displacement| any defect can produce, mm.
  double MaxAbsDisplacementMm() const;
  bool empty() const { return prepared_.empty(); }

 private:
  struct Prepared {
    Defect defect;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();  // bump/dent/pocket centre, face centroid
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   // plane normal or cylinder axis
    Eigen::Vector3d axis_origin = Eigen::Vector3d::Zero();
    double face_radius_mm = 1.0;  // flatness: max in-plane distance from the centroid
    double axial_min = 0.0, axial_max = 1.0;  // taper: axial extent of the face
    double outward_radial_sign = 1.0;  // cylinder: +1 when outward points away from the axis
  };
  std::vector<Prepared> prepared_;
  std::vector<std::vector<int>> by_face_;  // face id -> indices into prepared_
};

}  // namespace cadinspect
