#pragma once
// Why the scene stage left a scan point out of registration and measurement. Every point of
// a scan carries one reason (kKept for the points the later stages use), so that no point
// is lost silently: the aligned scan and points.csv write it per point, pose.json and
// result.json count them.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cadinspect {

enum class SceneReason : uint8_t {
  kKept,                // used by registration and measurement
  kNonFinite,           // NaN / Inf coordinates
  kCrop,                // outside the user's crop region
  kSupportPlane,        // on the support plane (table) or on its far side
  kStatisticalOutlier,  // mean distance to its k nearest neighbours far above the scan's
  kRadiusOutlier,       // too few neighbours within the radius
  kCluster,             // in a cluster too small to hold the part
  kCadCrop,             // outside the CAD-frame region at the found pose (the user's crop, or the search margin)
};
inline constexpr int kNumSceneReasons = 8;
const char* ToString(SceneReason reason);  // "kept", "non_finite", "crop", "support_plane", ...
bool FromString(const std::string& text, SceneReason* reason);

// Points per reason, indexed by the enum's value.
using SceneReasonCounts = std::array<size_t, kNumSceneReasons>;
SceneReasonCounts CountSceneReasons(const std::vector<SceneReason>& reasons);

}  // namespace cadinspect
