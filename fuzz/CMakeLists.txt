# The sanitizer build (CADINSPECT_FUZZ=ON, clang; ./dev.sh test builds it in build-fuzz/, see
# fuzz/README.md): a libFuzzer target for every reader and spec parser, each run as a CTest
# test (label fuzz) for $CADINSPECT_FUZZ_SECONDS from a seed corpus copied from fixtures/,
# and the reader and spec unit tests under the same AddressSanitizer + UBSan.

# Of inspect/, the targets need the tolerance specification alone (inspect/ itself needs every
# module below it).
cadinspect_add_library(NAME fuzz_tolerance_spec
  SOURCES ${PROJECT_SOURCE_DIR}/inspect/tolerance_spec.cpp
  PUBLIC_DEPS cadinspect::common cadinspect::cad
  PRIVATE_DEPS cadinspect::acquisition yaml-cpp)

# cadinspect_add_fuzzer(name SOURCE file [EXTENSION .ext] DEPS ... SEEDS fixture files ... DICT file)
# Target fuzz_<name> and CTest test fuzz/<name> (run_fuzzer.sh): the seeds are copied into
# seeds/<name>, new inputs go to corpus/<name> (kept between runs), findings to findings/<name>-*.
function(cadinspect_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE;EXTENSION;DICT" "DEPS;SEEDS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${ARG_SOURCE})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  if(ARG_EXTENSION)
    target_compile_definitions(${target} PRIVATE CADINSPECT_FUZZ_EXTENSION="${ARG_EXTENSION}")
  endif()
  set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds/${name})
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${seeds} ${corpus} ${CMAKE_CURRENT_BINARY_DIR}/findings)
  foreach(seed ${ARG_SEEDS})
    file(COPY ${PROJECT_SOURCE_DIR}/fixtures/${seed} DESTINATION ${seeds})
  endforeach()
  add_test(NAME fuzz/${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${target}>
            ${CMAKE_CURRENT_SOURCE_DIR}/dict/${ARG_DICT} ${corpus} ${seeds}
            ${CMAKE_CURRENT_BINARY_DIR}/findings/${name}-)
  set_tests_properties(fuzz/${name} PROPERTIES LABELS fuzz)
endfunction()

cadinspect_add_fuzzer(scan_ply SOURCE fuzz_scan.cpp EXTENSION .ply DEPS cadinspect::scan_io DICT ply.dict
  SEEDS scans/cloud_binary_be.ply meshes/cube_faces_ascii.ply)
cadinspect_add_fuzzer(scan_pcd SOURCE fuzz_scan.cpp EXTENSION .pcd DEPS cadinspect::scan_io DICT pcd.dict
  SEEDS scans/grid_organised.pcd)
cadinspect_add_fuzzer(scan_xyz SOURCE fuzz_scan.cpp EXTENSION .xyz DEPS cadinspect::scan_io DICT xyz.dict
  SEEDS scans/points_semicolon.csv scans/points_intensity.asc scans/points_normals_crlf.xyz)
cadinspect_add_fuzzer(mesh_stl SOURCE fuzz_mesh.cpp EXTENSION .stl DEPS cadinspect::cad DICT stl.dict
  SEEDS meshes/cube_ascii.stl meshes/cube_binary.stl meshes/cube_ascii_crlf.stl)
cadinspect_add_fuzzer(mesh_obj SOURCE fuzz_mesh.cpp EXTENSION .obj DEPS cadinspect::cad DICT obj.dict
  SEEDS meshes/cube_quads.obj)
cadinspect_add_fuzzer(mesh_ply SOURCE fuzz_mesh.cpp EXTENSION .ply DEPS cadinspect::cad DICT ply.dict
  SEEDS meshes/cube_faces_ascii.ply)
cadinspect_add_fuzzer(tolerance_spec SOURCE fuzz_tolerance_spec.cpp DEPS cadinspect::fuzz_tolerance_spec
  DICT tolerance.dict SEEDS demo/tolerances.yaml)
cadinspect_add_fuzzer(sensor_options SOURCE fuzz_sensor_options.cpp DEPS cadinspect::acquisition DICT sensor.dict
  SEEDS demo/sensor.yaml)
cadinspect_add_fuzzer(defect_spec SOURCE fuzz_defect_spec.cpp DEPS cadinspect::acquisition DICT defects.dict
  SEEDS demo/defects_bump.yaml demo/defects_dent.yaml)
cadinspect_add_fuzzer(cad_front_end SOURCE fuzz_cad_front_end.cpp DEPS cadinspect::cad DICT cad.dict
  SEEDS demo/demo_part.igs demo/demo_part.stp)

# The reader and spec unit tests under the same sanitizers (CTest names as in build/).
foreach(test file_read_test text_parse_test binary_scalars_test ply_format_test json_text_test utf8_text_test
    staged_directory_test)
  cadinspect_add_test(common ${test} SOURCES ${PROJECT_SOURCE_DIR}/tests/common/${test}.cpp)
endforeach()
cadinspect_add_test(cad mesh_io_test SOURCES ${PROJECT_SOURCE_DIR}/tests/cad/mesh_io_test.cpp DEPS cadinspect::cad)
foreach(test cad_file_check_test cad_read_child_test cad_reader_test model_cache_test)
  cadinspect_add_test(cad ${test} SOURCES ${PROJECT_SOURCE_DIR}/tests/cad/${test}.cpp
    ${PROJECT_SOURCE_DIR}/tests/cad/occt_test_shapes.cpp DEPS cadinspect::cad cadinspect_occt)
endforeach()
cadinspect_add_test(cad occt_reader_test SOURCES ${PROJECT_SOURCE_DIR}/tests/cad/occt_reader_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/cad/occt_model_checks.cpp ${PROJECT_SOURCE_DIR}/tests/cad/occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt)
foreach(test scan_io_test scan_io_hostile_test truth_io_test)
  cadinspect_add_test(acquisition ${test} SOURCES ${PROJECT_SOURCE_DIR}/tests/acquisition/${test}.cpp
    DEPS cadinspect::scan_io)
endforeach()
foreach(test sensor_options_test defect_spec_test)
  cadinspect_add_test(acquisition ${test} SOURCES ${PROJECT_SOURCE_DIR}/tests/acquisition/${test}.cpp
    DEPS cadinspect::acquisition)
endforeach()
cadinspect_add_test(inspect tolerance_spec_test SOURCES ${PROJECT_SOURCE_DIR}/tests/inspect/tolerance_spec_test.cpp
  DEPS cadinspect::fuzz_tolerance_spec)

# OpenCASCADE leaks a few objects of its own (IFSelect editors, STEP writer tables); the stacks
# end inside its libraries, which are not instrumented. Our leaks are still reported.
set(lsan LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0)
get_property(tests DIRECTORY PROPERTY TESTS)
foreach(test ${tests})
  set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT ${lsan})
endforeach()
