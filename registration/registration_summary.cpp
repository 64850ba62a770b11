// RegistrationOptions::Check, the enums' strings and RegistrationSummary's reports.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "registration/registration.h"

namespace cadinspect {
namespace {

template <typename Enum, size_t N>
bool Lookup(const char* const (&names)[N], const std::string& text, Enum* value) {
  for (size_t i = 0; i < N; ++i) {
    if (text == names[i]) {
      *value = static_cast<Enum>(i);
      return true;
    }
  }
  return false;
}

const char* const kModeNames[] = {"auto", "always", "never"};
const char* const kTerminationNames[] = {"not_run", "converged", "iteration_limit", "bad_input", "failed", "cancelled",
                                        "no_pose_found"};
const char* const kFlagNames[] = {"too_few_inliers", "residual_too_high", "unobservable_dof",
                                  "uncertain_pose", "not_converged", "ambiguous_pose",
                                  "ambiguous_defect", "unexplained_face"};

std::string Num(double v, int precision = 4) {
  if (std::isinf(v)) return "inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
  return buffer;
}

}  // namespace

const char* ToString(CoarseAlignmentMode mode) { return kModeNames[static_cast<int>(mode)]; }
bool FromString(const std::string& text, CoarseAlignmentMode* mode) { return Lookup(kModeNames, text, mode); }
const char* ToString(RegistrationSummary::Termination t) { return kTerminationNames[static_cast<int>(t)]; }
bool FromString(const std::string& text, RegistrationSummary::Termination* t) {
  return Lookup(kTerminationNames, text, t);
}
const char* ToString(RegistrationFlag flag) { return kFlagNames[static_cast<int>(flag)]; }
bool FromString(const std::string& text, RegistrationFlag* flag) { return Lookup(kFlagNames, text, flag); }

bool RegistrationReliabilityOptions::Check(std::string* error) const {
  auto fail = [&](const char* field, double value, const char* rule) {
    std::ostringstream m;
    m << "RegistrationReliabilityOptions::" << field << " = " << value << ", must be " << rule;
    *error = m.str();
    return false;
  };
  if (!(min_inlier_fraction >= 0.0 && min_inlier_fraction <= 1.0)) {
    return fail("min_inlier_fraction", min_inlier_fraction, "in [0, 1]");
  }
  if (min_inliers < 7) return fail("min_inliers", min_inliers, ">= 7");
  if (!(max_rms_residual_mm > 0.0)) return fail("max_rms_residual_mm", max_rms_residual_mm, "> 0");
  if (!(noise_sigma_mm >= 0.0) || !std::isfinite(noise_sigma_mm)) return fail("noise_sigma_mm", noise_sigma_mm, ">= 0");
  if (!(max_rms_residual_sigmas > 0.0)) return fail("max_rms_residual_sigmas", max_rms_residual_sigmas, "> 0");
  if (!(max_pose_sigma_ratio > 0.0)) return fail("max_pose_sigma_ratio", max_pose_sigma_ratio, "> 0");
  if (!(min_relative_eigenvalue >= 0.0 && min_relative_eigenvalue < 1.0)) {
    return fail("min_relative_eigenvalue", min_relative_eigenvalue, "in [0, 1)");
  }
  if (!(max_rotation_sigma_deg > 0.0)) return fail("max_rotation_sigma_deg", max_rotation_sigma_deg, "> 0");
  if (!(max_translation_sigma_mm > 0.0)) return fail("max_translation_sigma_mm", max_translation_sigma_mm, "> 0");
  return true;
}

bool RegistrationOptions::Check(std::string* error) const {
  auto fail = [&](const char* field, double value, const char* rule) {
    std::ostringstream m;
    m << "RegistrationOptions::" << field << " = " << value << ", must be " << rule;
    *error = m.str();
    return false;
  };
  // A nested stage's message, prefixed with the member that holds it.
  auto nested = [&](const char* member, bool valid, const std::string& message) {
    if (!valid) *error = std::string("RegistrationOptions::") + member + ": " + message;
    return valid;
  };
  std::string e;
  if (!nested("lmeds", lmeds.Check(&e), e)) return false;
  if (score_subset_size != 0 && score_subset_size < 100) {
    return fail("score_subset_size", score_subset_size, "0 (all) or >= 100");
  }
  if (!nested("inlier_icp", inlier_icp.Check(&e), e)) return false;
  if (inlier_icp_max_points < 7) return fail("inlier_icp_max_points", inlier_icp_max_points, ">= 7");
  if (!nested("high_breakdown", high_breakdown.Check(&e), e)) return false;
  if (!nested("refinement", refinement.Check(&e), e)) return false;
  if (!nested("exclusion", exclusion.Check(&e), e)) return false;
  if (!nested("defects", defects.Check(&e), e)) return false;
  for (int id : alignment_face_ids) {
    if (id < 1) return fail("alignment_face_ids", id, "1-based face ids");
  }
  if (max_refinement_points != 0 && max_refinement_points < 100) {
    return fail("max_refinement_points", max_refinement_points, "0 (all) or >= 100");
  }
  if (!nested("coarse", coarse.Check(&e), e)) return false;
  if (!nested("reliability", reliability.Check(&e), e)) return false;
  if (!(max_extent_ratio > 1.0) || !std::isfinite(max_extent_ratio)) {
    return fail("max_extent_ratio", max_extent_ratio, "finite and > 1");
  }
  return true;
}

bool RegistrationSummary::reliable() const { return ok() && flags.empty(); }

bool RegistrationSummary::HasFlag(RegistrationFlag flag) const {
  return std::find(flags.begin(), flags.end(), flag) != flags.end();
}

std::string RegistrationSummary::BriefReport() const {
  std::ostringstream out;
  out << "registration: " << ToString(termination);
  if (ok()) {
    out << ", " << (reliable() ? "reliable" : "UNRELIABLE") << ", inliers " << num_inliers << "/"
        << num_finite_points << " (" << Num(100.0 * inlier_fraction, 3) << " %), residual median "
        << Num(median_residual_mm) << " mm RMS " << Num(rms_residual_mm) << " mm, 1-sigma "
        << Num(rotation_sigma_deg, 2) << " deg / " << Num(translation_sigma_mm, 2) << " mm";
  }
  if (!flags.empty()) {
    out << ", flags:";
    for (RegistrationFlag f : flags) out << " " << ToString(f);
  }
  if (!message.empty()) out << " — " << message;
  return out.str();
}

std::string RegistrationSummary::FullReport() const {
  std::ostringstream out;
  out << "termination:            " << ToString(termination) << "\n"
      << "message:                " << message << "\n"
      << "reliable:               " << (reliable() ? "yes" : "no") << "\n"
      << "flags:                 ";
  if (flags.empty()) out << " none";
  for (RegistrationFlag f : flags) out << " " << ToString(f);
  const Eigen::Matrix4d m = cad_from_scan.Matrix();
  out << "\ncad_from_scan:\n";
  for (int r = 0; r < 4; ++r) {
    char line[160];
    std::snprintf(line, sizeof line, "  %14.9f %14.9f %14.9f %14.6f\n", m(r, 0), m(r, 1), m(r, 2), m(r, 3));
    out << line;
  }
  out << "points:                 " << num_points << " (" << num_finite_points << " finite)\n"
      << "extent scan / CAD:      " << Num(scan_extent_mm) << " mm / " << Num(cad_extent_mm) << " mm\n"
      << "coarse alignment:       " << (coarse_alignment_run ? "yes, " + std::to_string(coarse_candidates) + " candidates" : std::string("no")) << "\n"
      << "LMedS trials:           " << lmeds_trials << ", best sqrt(median r^2) " << Num(lmeds_median_mm) << " mm\n"
      << "high-breakdown stage:   " << high_breakdown_subsets << " minimal subsets, median distance "
      << Num(high_breakdown_median_mm) << " mm\n"
      << "excluded from fit:     ";
  if (excluded_faces.empty()) out << " none";
  for (const FaceOffset& f : excluded_faces) {
    out << " face " << f.face_id << " (" << Num(f.offset_mm) << " mm, " << Num(100.0 * f.share, 3) << " %)";
  }
  if (has_alternative) {
    const PoseError e =
        ComparePoses(alternative_cad_from_scan, cad_from_scan, cad_from_scan.Inverse() * covariance_centre_in_cad);
    out << "\nas well explained:      " << Num(e.rotation_deg) << " deg / " << Num(e.translation_mm)
        << " mm away, excluding";
    for (const FaceOffset& f : alternative_excluded_faces) {
      out << " face " << f.face_id << " (" << Num(f.offset_mm) << " mm)";
    }
  }
  out << "\n"
      << "outlier-free subsample: " << Num(outlier_free_sample_probability, 3) << " per trial, "
      << Num(outlier_free_trial_probability, 3) << " over all trials\n"
      << "final ICP iterations:   " << iterations << (exact_surface ? " (exact NURBS)" : " (tessellation)") << "\n"
      << "inliers:                " << num_inliers << " (" << Num(100.0 * inlier_fraction, 4) << " %), robust scale s "
      << Num(robust_scale_mm) << " mm\n"
      << "residual of inliers:    median " << Num(median_residual_mm) << " mm, RMS " << Num(rms_residual_mm) << " mm\n"
      << "1-sigma uncertainty:    " << Num(rotation_sigma_deg) << " deg, " << Num(translation_sigma_mm)
      << " mm at (" << Num(covariance_centre_in_cad.x(), 6) << ", " << Num(covariance_centre_in_cad.y(), 6)
      << ", " << Num(covariance_centre_in_cad.z(), 6) << ") mm\n"
      << "relative eigenvalues:  ";
  for (int k = 0; k < 6; ++k) out << " " << Num(relative_eigenvalues(k), 3);
  out << "\ntime:                   " << Num(seconds, 3) << " s (LMedS " << Num(lmeds_seconds, 3) << ", refinement "
      << Num(refine_seconds, 3) << ", coarse alignment " << Num(coarse_seconds, 3) << ", final residuals "
      << Num(finish_seconds, 3) << ")\n";
  return out.str();
}

}  // namespace cadinspect
