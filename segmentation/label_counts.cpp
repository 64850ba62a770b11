#include "segmentation/label_counts.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include "segmentation/face_coverage.h"

namespace cadinspect {

void CountLabels(const CadModel& model, const std::vector<Eigen::Vector3d>& points,
                 const std::vector<PointLabel>& labels, double coverage_cell_mm, SegmentationSummary* summary) {
  const size_t n = labels.size();
  const int num_faces = static_cast<int>(model.faces.size());
  summary->faces.resize(static_cast<size_t>(num_faces));
  for (int f = 0; f < num_faces; ++f) summary->faces[f].face_id = f + 1;
  std::vector<Eigen::Vector3d> feet(n);
  std::vector<int> face_ids(n, 0);
  // Counted in parallel (integer sums: the same in any order).
  struct Counts {
    int invalid = 0, unreliable = 0, labelled = 0, by_distance = 0, outliers = 0, spikes = 0,
        ambiguous = 0, disagrees = 0;
    std::vector<int> points, nearest_unlabelled;  // per face
  };
  tbb::combinable<Counts> counts([&] {
    Counts c;
    c.points.assign(static_cast<size_t>(num_faces), 0);
    c.nearest_unlabelled.assign(static_cast<size_t>(num_faces), 0);
    return c;
  });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 16384), [&](const tbb::blocked_range<size_t>& r) {
    Counts& c = counts.local();
    for (size_t i = r.begin(); i < r.end(); ++i) {
      const PointLabel& l = labels[i];
      if (!points[i].allFinite()) ++c.invalid;
      if (l.fit_status != LocalFitStatus::kOk && l.nearest_face_id > 0) ++c.unreliable;
      switch (l.reason) {
        case LabelReason::kLabelled:
          ++c.labelled;
          c.by_distance += l.by_distance_only;
          break;
        case LabelReason::kOutlier:
          ++c.outliers;
          if (l.nearest_face_id > 0) ++c.spikes;
          break;
        case LabelReason::kAmbiguous: ++c.ambiguous; break;
        case LabelReason::kDisagrees: ++c.disagrees; break;
      }
      if (l.face_id > 0) {
        ++c.points[l.face_id - 1];
        feet[i] = l.foot;
        face_ids[i] = l.face_id;
      } else if (l.nearest_face_id > 0) {
        ++c.nearest_unlabelled[l.nearest_face_id - 1];
      }
    }
  });
  counts.combine_each([&](const Counts& c) {
    summary->invalid_points += c.invalid;
    summary->unreliable_fits += c.unreliable;
    summary->labelled += c.labelled;
    summary->labelled_by_distance_only += c.by_distance;
    summary->outliers += c.outliers;
    summary->spikes += c.spikes;
    summary->ambiguous += c.ambiguous;
    summary->disagrees += c.disagrees;
    for (int f = 0; f < num_faces; ++f) {
      summary->faces[f].points += c.points[f];
      summary->faces[f].nearest_unlabelled += c.nearest_unlabelled[f];
    }
  });
  const FaceCoverage coverage =
      ComputeFaceCoverage(model.mesh, num_faces, feet, face_ids, coverage_cell_mm);
  for (int f = 0; f < num_faces; ++f) {
    summary->faces[f].area_mm2 = coverage.area_mm2[f];
    summary->faces[f].coverage = coverage.coverage[f];
  }
}

}  // namespace cadinspect
