#pragma once
// The whole-part row of an inspection: every non-outlier point of the inspected faces, each
// counted against its own face's band.

#include <cstddef>
#include <vector>

#include "inspect/inspection_result.h"

namespace cadinspect {

// The part's statistics from the inspected faces (their statistics already computed, records'
// statuses set): moments, percentiles and extremes of every non-outlier point of the inspected
// faces (points_by_face: scan indices per face, PointsByFace), the band counts, excess volume
// and area the sums of the faces', coverage the area-weighted mean. Cp/Cpk need one band: NaN
// when the faces' bands differ from spec.defaults.
DeviationStatistics PartStatistics(const ToleranceSpec& spec, const std::vector<FaceResult>& faces,
                                   const std::vector<std::vector<size_t>>& points_by_face,
                                   const std::vector<PointRecord>& records);

}  // namespace cadinspect
