#pragma once
// A high-breakdown fine registration: least median of squares over minimal subsets of the
// linearised point-to-plane distances (Rousseeuw and Leroy's LMedS with 6-point elemental
// sets), the best subsets locally optimised (Chum, Matas and Kittler, "Locally Optimized
// RANSAC") and compared by Tukey's biweight at the median's scale (Torr and Zisserman's MSAC
// idea: a point counts by how well it fits, a point off counts once). Six point-to-plane
// constraints fix a rigid motion, so at half the near points off (clutter touching the part,
// a face machined too deep) one subset in 64 is clean, and a few hundred subsets meet one
// almost surely; the subsample ICP of the paper's LMedS stage
// needs a clean 60-point sample, which a 30 % defective face makes a 1e-9 event.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "common/rigid_transform.h"
#include "common/rng.h"
#include "registration/surface_model.h"

namespace cadinspect {

struct MinimalSubsetOptions {
  // Share of the near points that may be off (anything but the majority's surface) while the
  // stage still meets a clean subset: 0.5, the median's breakdown point.
  double max_outlier_fraction = 0.5;
  // Probability of at least one clean 6-point subset at max_outlier_fraction; it sets the
  // number of subsets, ln(1 - p) / ln(1 - (1 - f)^6): 439 at p = 0.999, f = 0.5.
  double confidence = 0.999;
  // Points every subset's motion is ranked on (a median of 2000 points is good to ~3 %, enough
  // to rank), and how many of the best are then refined and scored on every near point.
  int rank_points = 2000;
  int finalists = 32;
  // The subsets' motions are ranked, and the finalists refined (polish_rounds rounds of
  // reweighted least squares) and compared, by Tukey's biweight with c = tukey_factor * s, s
  // the scale of the best median: the M-estimator's own objective (inlier_refinement.h).
  double tukey_factor = 4.685;
  int polish_rounds = 3;
  // A direction in which a subset's 6 x 6 system (rotation scaled by the points' RMS radius)
  // has a singular value below this fraction of its largest stays at the start pose: the
  // subset would place it no better than 1 / this times the noise (six points of one plane
  // fix only 3 of the 6 degrees of freedom).
  double min_relative_singular_value = 0.1;
  // Cut of the result's MajorityScale reweighting, in robust scales of its median.
  double inlier_factor = 2.5;
  bool Check(std::string* error) const;
};

struct MinimalSubsetResult {
  RigidTransform cad_from_scan;  // the best motion applied to the start pose
  double median_mm = std::numeric_limits<double>::infinity();  // median distance of the near points there (linearised)
  double scale_mm = std::numeric_limits<double>::infinity();   // MajorityScale there
  size_t near_points = 0;  // points with a foot within the search radius, off face boundaries
  int subsets = 0;         // minimal subsets tried
  bool moved = false;      // a subset's motion beat the start pose
};

// points: scan points (scan frame); start: pose to linearise at; search_radius_mm: how far a
// point may lie from the surface at start to take part; only points whose foot lies on a face
// of fit_faces take part (empty: every face). Subsets are drawn with rng. The start pose is
// returned unchanged when fewer than 7 points are near.
MinimalSubsetResult RunMinimalSubsetLmeds(const MinimalSubsetOptions& options, const SurfaceModel& surface,
                                          const std::vector<Eigen::Vector3d>& points, const RigidTransform& start,
                                          double search_radius_mm, const FaceMask& fit_faces, Rng* rng);

}  // namespace cadinspect
