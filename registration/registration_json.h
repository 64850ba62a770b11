#pragma once
// pose.json: the registration's result as JSON. The inspection's result.json embeds the same
// object (ToJson), so both files carry the same field names.

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "common/rigid_transform.h"
#include "common/status.h"
#include "registration/registration.h"
#include "registration/scene_registration.h"

namespace cadinspect {

// Fills *out with an object holding at least "cad_from_scan" (4x4 row-major, p_in_cad =
// M * p_in_scan), "inlier_fraction", "median_residual_mm", "reliable" and "flags" (strings),
// plus termination, message, residuals, covariance (6x6 row-major, rad / mm), 1-sigma
// uncertainties and the LMedS figures. The inlier mask is not included.
void ToJson(const RegistrationSummary& summary, nlohmann::json* out);

// Writes ToJson(summary) to path atomically (2-space indent, trailing newline).
Status WriteRegistrationJson(const std::string& path, const RegistrationSummary& summary);

// ToJson(summary.registration), plus, when the scene stage changed anything, "scene" (its
// termination, noise, kept count, points removed per SceneReason, steps, planes, clusters).
// reasons: the scene stage's per-point reasons (empty: none recorded).
void ToJson(const SceneRegistrationSummary& summary, const std::vector<SceneReason>& reasons, nlohmann::json* out);
Status WriteRegistrationJson(const std::string& path, const SceneRegistrationSummary& summary,
                             const std::vector<SceneReason>& reasons);

// Reads "cad_from_scan" (and "reliable" when reliable is non-null) back from a pose.json.
Status ReadRegistrationJson(const std::string& path, RigidTransform* cad_from_scan,
                            bool* reliable = nullptr);

}  // namespace cadinspect
