cadinspect_add_library(NAME common
  SOURCES
    atomic_file.cpp
    file_parse.cpp
    knn_index.cpp
    logging.cpp
    number_format.cpp
    ply_format.cpp
    progress.cpp
    rigid_transform.cpp
    rng.cpp
    spatial_order.cpp
    status.cpp
    units.cpp
  PUBLIC_DEPS Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS nanoflann::nanoflann TBB::tbb)
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/common/version.h @ONLY)
