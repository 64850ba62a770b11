#include "inspect/inspection_options.h"

namespace cadinspect {

bool InspectionOptions::Check(std::string* error) const {
  if (!registration.Check(error) || !segmentation.Check(error) || !form.Check(error)) return false;
  if (min_form_fit_points < 6) {
    if (error) *error = "InspectionOptions::min_form_fit_points = " + std::to_string(min_form_fit_points) + ", must be >= 6";
    return false;
  }
  if (!(max_edge_offset_mm > 0.0)) {
    if (error) *error = "InspectionOptions::max_edge_offset_mm = " + std::to_string(max_edge_offset_mm) + ", must be > 0";
    return false;
  }
  if (!(defect_support_radius_mm >= 0.0) || defect_min_support < 0) {
    if (error) *error = "InspectionOptions::defect_support_radius_mm / defect_min_support must be >= 0";
    return false;
  }
  if (max_form_fit_points < 0) {
    if (error) *error = "InspectionOptions::max_form_fit_points = " + std::to_string(max_form_fit_points) + ", must be >= 0";
    return false;
  }
  return true;
}

}  // namespace cadinspect
