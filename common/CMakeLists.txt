# The sanitizer build keeps AddressSanitizer's allocator: memory tuning replaces operator new.
if(CADINSPECT_FUZZ)
  set(memory_tuning memory_tuning_none.cpp)
else()
  set(memory_tuning memory_tuning.cpp)
endif()
cadinspect_add_library(NAME common
  SOURCES
    atomic_file.cpp
    binary_scalars.cpp
    file_read.cpp
    json_text.cpp
    knn_index.cpp
    logging.cpp
    ${memory_tuning}
    number_format.cpp
    ply_format.cpp
    progress.cpp
    rigid_transform.cpp
    rng.cpp
    spatial_order.cpp
    staged_directory.cpp
    status.cpp
    text_parse.cpp
    units.cpp
    utf8_text.cpp
  PUBLIC_DEPS Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE_DEPS nanoflann::nanoflann TBB::tbb)
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/common/version.h @ONLY)
