#include "inspect/inspection_result.h"

namespace cadinspect {

const char* ToString(PointStatus status) {
  switch (status) {
    case PointStatus::kInBand: return "in_band";
    case PointStatus::kAbove: return "above";
    case PointStatus::kBelow: return "below";
    case PointStatus::kOutlier: return "outlier";
    case PointStatus::kUnlabelled: return "unlabelled";
    case PointStatus::kNotInspected: return "not_inspected";
  }
  return "unlabelled";
}

bool FromString(const std::string& text, PointStatus* status) {
  for (PointStatus s : {PointStatus::kInBand, PointStatus::kAbove, PointStatus::kBelow, PointStatus::kOutlier,
                        PointStatus::kUnlabelled, PointStatus::kNotInspected}) {
    if (text == ToString(s)) {
      *status = s;
      return true;
    }
  }
  return false;
}

}  // namespace cadinspect
