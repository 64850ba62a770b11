#pragma once
// How much of the CAD's sensor-facing surface a pose explains: the CAD's outside samples
// that face the sensor (within the sensor's incidence limit) and that no other part of the
// CAD hides from it, and of those the share with a scan point on the surface there (within a
// lateral radius along it and a distance across it). The score of a pose hypothesis in
// clutter: a wrong pose, or a different part in the CAD's place, leaves most of the facing
// surface unexplained whatever the clutter around it.

#include <Eigen/Core>
#include <vector>

#include "common/rigid_transform.h"
#include "registration/outside_surface.h"

namespace cadinspect {

class KnnIndex;
class MeshIndex;

struct VisibleCoverage {
  int facing = 0;     // samples facing the sensor, not hidden by the part itself
  int explained = 0;  // of which a scan point lies on the surface there
  double fraction() const { return facing > 0 ? static_cast<double>(explained) / facing : 0.0; }
};

// samples: the CAD's outside samples (CAD frame, outward normals); cad: its tessellation (for
// the self-occlusion rays); eye_in_scan: the sensor's position; scan_points and their
// scan_index (scan frame). A sample is explained by a scan point within normal_mm across the
// surface and lateral_mm along it (divided by the cosine of the incidence: an oblique surface
// is sampled more sparsely). Samples seen at more than max_incidence_deg from their
// normal do not count (a sensor returns nothing there).
VisibleCoverage MeasureVisibleCoverage(const OrientedPoints& samples, const MeshIndex& cad,
                                       const RigidTransform& cad_from_scan, const Eigen::Vector3d& eye_in_scan,
                                       const std::vector<Eigen::Vector3d>& scan_points, const KnnIndex& scan_index,
                                       double lateral_mm, double normal_mm, double max_incidence_deg = 75.0);

}  // namespace cadinspect
