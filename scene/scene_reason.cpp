#include "scene/scene_reason.h"

namespace cadinspect {

const char* ToString(SceneReason reason) {
  switch (reason) {
    case SceneReason::kKept: return "kept";
    case SceneReason::kNonFinite: return "non_finite";
    case SceneReason::kCrop: return "crop";
    case SceneReason::kSupportPlane: return "support_plane";
    case SceneReason::kStatisticalOutlier: return "statistical_outlier";
    case SceneReason::kRadiusOutlier: return "radius_outlier";
    case SceneReason::kCluster: return "cluster";
    case SceneReason::kCadCrop: return "cad_crop";
  }
  return "kept";
}

bool FromString(const std::string& text, SceneReason* reason) {
  for (int k = 0; k < kNumSceneReasons; ++k) {
    const auto r = static_cast<SceneReason>(k);
    if (text == ToString(r)) {
      *reason = r;
      return true;
    }
  }
  return false;
}

SceneReasonCounts CountSceneReasons(const std::vector<SceneReason>& reasons) {
  SceneReasonCounts counts{};
  for (SceneReason r : reasons) ++counts[static_cast<size_t>(r)];
  return counts;
}

}  // namespace cadinspect
