#pragma once
// The rules that make a labelled point an outlier of its face before its statistics are
// taken (docs/verdict_rules.md "What a face's statistics count"): a wrong label found by
// re-projection onto the whole CAD, a point beyond the face's trimmed edge, an isolated point
// out of band. Each rule is one function; InspectFace (inspect/face_inspection.h) applies them.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "inspect/inspection_result.h"

namespace cadinspect {

class CadProjector;

// The points labelled with one face while the rules run (#F each).
struct FacePoints {
  const std::vector<size_t>& index;       // scan indices, ascending (PointsByFace)
  std::vector<Eigen::Vector3d> p_in_cad;  // mm
  std::vector<double> deviation_mm;       // signed deviation; NaN once excluded
  std::vector<uint8_t> excluded;          // 1: an outlier by one of the rules
};
// The face's points (index into records) with their deviations, none excluded.
FacePoints GatherFacePoints(const std::vector<size_t>& index, const std::vector<PointRecord>& records);

// Re-projection of suspected mislabels: every labelled point of an inspected face lying
// outside its band (but within outlier_distance_mm) is projected onto the whole CAD; when
// another face is nearer by more than ambiguity_margin_mm the label is wrong (typically a
// point of a side face just below an edge), not a defect. tolerances: per face, index id - 1.
// Returns #P flags, 1: mislabelled.
std::vector<uint8_t> FindMislabelledPoints(const std::vector<PointRecord>& records,
                                           const std::vector<FaceTolerance>& tolerances,
                                           double outlier_distance_mm, double ambiguity_margin_mm,
                                           const CadProjector& projector);

// Excludes the face's points flagged in mislabelled (#P flags, or empty: none).
void ExcludeMislabelled(const std::vector<uint8_t>& mislabelled, FacePoints* face);

// Edge filter: excludes the points whose offset from their foot point has a tangential part
// (across the surface normal) above max_edge_offset_mm. Such a foot is clamped to the face's
// trimmed boundary, so the signed distance is not a deviation of this face. labelling.labels
// is indexed by face->index.
void ExcludeBeyondEdge(const Labelling& labelling, double max_edge_offset_mm, FacePoints* face);

// Isolated-point rule: excludes the out-of-band points (of those not yet excluded, within
// outlier_distance_mm) that fewer than min_support other out-of-band points on the same side
// of the band support within support_radius_mm. min_support 0 or radius 0: nothing. Returns
// how many were excluded.
size_t ExcludeIsolatedOutOfBand(const FaceTolerance& band, double outlier_distance_mm, double support_radius_mm,
                                int min_support, FacePoints* face);

}  // namespace cadinspect
