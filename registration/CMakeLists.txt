cadinspect_add_library(NAME registration
  SOURCES
    coarse_alignment.cpp
    defect_hypotheses.cpp
    face_offsets.cpp
    horn_fit.cpp
    icp.cpp
    inlier_refinement.cpp
    linearised_pass.cpp
    lmeds_icp.cpp
    minimal_subset_lmeds.cpp
    point_to_plane.cpp
    pose_covariance.cpp
    robust_scale.cpp
    register_attempt.cpp
    registration.cpp
    registration_json.cpp
    registration_cad.cpp
    registration_summary.cpp
    exact_surface.cpp
    outside_surface.cpp
    scene_registration.cpp
    surface_model.cpp
    visible_coverage.cpp
  PUBLIC_DEPS cadinspect::common cadinspect::cad cadinspect::acquisition cadinspect::scene nlohmann_json::nlohmann_json
  PRIVATE_DEPS TBB::tbb)
