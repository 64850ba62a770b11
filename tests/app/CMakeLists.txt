cadinspect_add_test(app commands_test SOURCES commands_test.cpp DEPS cadinspect::app)
cadinspect_add_test(app info_command_test SOURCES info_command_test.cpp DEPS cadinspect::acquisition nlohmann_json::nlohmann_json)
cadinspect_add_test(app deviation_command_test
  SOURCES deviation_command_test.cpp ${PROJECT_SOURCE_DIR}/tests/cad/occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(app simulate_command_test SOURCES simulate_command_test.cpp DEPS cadinspect::acquisition cadinspect::cad)
cadinspect_add_test(app info_command_cad_test
  SOURCES info_command_cad_test.cpp ${PROJECT_SOURCE_DIR}/tests/cad/occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt nlohmann_json::nlohmann_json)
cadinspect_add_test(app inspect_command_test SOURCES inspect_command_test.cpp DEPS nlohmann_json::nlohmann_json)
# Production: batch, SPC, the Slurm job array (tests start PostgreSQL and Slurm themselves).
add_library(cadinspect_small_scans STATIC small_scans.cpp)
target_link_libraries(cadinspect_small_scans PUBLIC cadinspect::testing cadinspect::acquisition cadinspect::cad)
cadinspect_add_test(app batch_manifest_test SOURCES batch_manifest_test.cpp DEPS cadinspect::app)
cadinspect_add_test(app batch_command_test SOURCES batch_command_test.cpp
  DEPS cadinspect_small_scans cadinspect::history nlohmann_json::nlohmann_json)
cadinspect_add_test(app spc_command_test SOURCES spc_command_test.cpp DEPS cadinspect_small_scans)
cadinspect_add_test(app slurm_batch_test SOURCES slurm_batch_test.cpp
  DEPS cadinspect_small_scans nlohmann_json::nlohmann_json)
# The register and report commands run through the real binary (their libraries' tests are in
# tests/registration and tests/reports).
cadinspect_add_test(app register_command_test
  SOURCES register_command_test.cpp ${PROJECT_SOURCE_DIR}/tests/registration/cad_part.cpp
  DEPS cadinspect::registration registration_analytic_part nlohmann_json::nlohmann_json)
cadinspect_add_test(app report_command_test
  SOURCES report_command_test.cpp ${PROJECT_SOURCE_DIR}/tests/reports/synthetic_result.cpp
  DEPS cadinspect::reports nlohmann_json::nlohmann_json)
add_dependencies(app_report_command_test cadinspect)
