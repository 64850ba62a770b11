cadinspect_add_library(NAME acquisition
  SOURCES
    scan.cpp
  PUBLIC_DEPS cadinspect::common cadinspect::cad
  PRIVATE_DEPS yaml-cpp TBB::tbb)
