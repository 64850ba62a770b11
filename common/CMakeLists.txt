cadinspect_add_library(NAME common
  SOURCES
    atomic_file.cpp
    logging.cpp
    progress.cpp
    rigid_transform.cpp
    rng.cpp
    status.cpp
    units.cpp
  PUBLIC_DEPS Eigen3::Eigen Threads::Threads)
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/common/version.h @ONLY)
