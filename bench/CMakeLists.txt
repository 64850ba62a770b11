# Benchmarks: built with the project, never run as tests. Figures go to bench/README.md.

# The main of every Google Benchmark executable (the process memory tuning of the program).
add_library(cadinspect_bench_main STATIC bench_main.cpp)
target_link_libraries(cadinspect_bench_main PUBLIC cadinspect::common benchmark::benchmark)

# Closest point, projection and index build speed vs OpenCASCADE, and vs Open3D's
# RaycastingScene when Debian's libopen3d-dev is found (benchmark only).
add_executable(bench_cad_queries bench_cad_queries.cpp)
target_link_libraries(bench_cad_queries PRIVATE cadinspect::cad cadinspect_occt cadinspect_bench_main TBB::tbb)
target_compile_definitions(bench_cad_queries PRIVATE CADINSPECT_DEFAULT_SHARED_DIR="${CADINSPECT_SHARED_DIR}")
find_package(Open3D QUIET)
if(Open3D_FOUND)
  target_link_libraries(bench_cad_queries PRIVATE Open3D::Open3D)
  target_compile_definitions(bench_cad_queries PRIVATE CADINSPECT_HAVE_OPEN3D)
endif()

# Scan file read/write speed: 5 M points, binary/ascii PLY and XYZ.
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE cadinspect::scan_io cadinspect_bench_main)

# Registration of 1 M points with 30 % clutter, ours vs Open3D point-to-plane + Tukey.
add_executable(bench_registration bench_registration.cpp ${PROJECT_SOURCE_DIR}/tests/registration/analytic_part.cpp)
target_link_libraries(bench_registration PRIVATE cadinspect::registration cadinspect_bench_main TBB::tbb)
target_compile_definitions(bench_registration PRIVATE CADINSPECT_FIXTURE_DIR="${CADINSPECT_FIXTURE_DIR}")
find_package(Open3D QUIET)
if(Open3D_FOUND)
  target_link_libraries(bench_registration PRIVATE Open3D::Open3D)
  target_compile_definitions(bench_registration PRIVATE CADINSPECT_HAVE_OPEN3D)
endif()

# Scan simulator: ~1 M points on a 50-face analytic model, target <= 3 s on 2 cores.
add_executable(bench_simulator bench_simulator.cpp)
target_link_libraries(bench_simulator PRIVATE cadinspect::acquisition cadinspect_bench_main)

# PDF report of a 55-face part with 1 M points, target <= 2 s on 2 cores.
add_executable(bench_report bench_report.cpp ${PROJECT_SOURCE_DIR}/tests/reports/synthetic_result.cpp)
target_link_libraries(bench_report PRIVATE cadinspect::reports cadinspect_bench_main)

# CSV writing: number formatters vs std::to_chars, points.csv of 1 M points.
add_executable(bench_result_files bench_result_files.cpp ${PROJECT_SOURCE_DIR}/tests/reports/synthetic_result.cpp)
target_link_libraries(bench_result_files PRIVATE cadinspect::reports cadinspect_bench_main)

# Segmentation of 1 M points on a 99-face analytic model, target <= 3 s on 2 cores, and
# nanoflann vs FLANN k-d tree rates. FLANN (libflann-dev) only here, when found.
add_executable(bench_segmentation bench_segmentation.cpp)
target_link_libraries(bench_segmentation PRIVATE cadinspect::segmentation cadinspect_bench_main)
find_library(CADINSPECT_FLANN_CPP flann_cpp)
find_library(CADINSPECT_LZ4 lz4)
find_path(CADINSPECT_FLANN_INCLUDE flann/flann.hpp)
if(CADINSPECT_FLANN_CPP AND CADINSPECT_LZ4 AND CADINSPECT_FLANN_INCLUDE)
  target_link_libraries(bench_segmentation PRIVATE ${CADINSPECT_FLANN_CPP} ${CADINSPECT_LZ4})
  target_include_directories(bench_segmentation PRIVATE ${CADINSPECT_FLANN_INCLUDE})
  target_compile_definitions(bench_segmentation PRIVATE CADINSPECT_HAVE_FLANN)
endif()

# History database: storing a 664-face inspection (<= 50 ms), SPC over 1 000 parts (<= 1 s)
# bench_batch.sh measures the batch overhead per part against `cadinspect inspect`.
add_executable(bench_history bench_history.cpp)
target_link_libraries(bench_history PRIVATE cadinspect::history cadinspect_bench_main)
