# Tests of registration/ (one file per source file).
add_library(registration_analytic_part STATIC analytic_part.cpp)
target_link_libraries(registration_analytic_part PUBLIC cadinspect::registration PRIVATE TBB::tbb)
target_include_directories(registration_analytic_part PUBLIC ${PROJECT_SOURCE_DIR})

cadinspect_add_test(registration registration_test SOURCES registration_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration horn_fit_test SOURCES horn_fit_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration point_to_plane_test SOURCES point_to_plane_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration pose_covariance_test SOURCES pose_covariance_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration icp_test SOURCES icp_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration lmeds_icp_test SOURCES lmeds_icp_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration coarse_alignment_test SOURCES coarse_alignment_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration inlier_refinement_test SOURCES inlier_refinement_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration registration_json_test SOURCES registration_json_test.cpp
  DEPS cadinspect::registration)
cadinspect_add_test(registration registration_cad_test SOURCES registration_cad_test.cpp cad_part.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration registration_real_test SOURCES registration_real_test.cpp cad_part.cpp
  DEPS cadinspect::registration cadinspect::acquisition registration_analytic_part)
cadinspect_add_test(registration registration_any_pose_test SOURCES registration_any_pose_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration scene_registration_test SOURCES scene_registration_test.cpp cad_part.cpp scene_fixture.cpp
  DEPS cadinspect::registration cadinspect::acquisition registration_analytic_part)
cadinspect_add_test(registration face_offsets_test SOURCES face_offsets_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
cadinspect_add_test(registration defect_alignment_test SOURCES defect_alignment_test.cpp cad_part.cpp
  DEPS cadinspect::registration cadinspect::acquisition registration_analytic_part)
cadinspect_add_test(registration defect_hypotheses_test SOURCES defect_hypotheses_test.cpp
  DEPS cadinspect::registration registration_analytic_part)
