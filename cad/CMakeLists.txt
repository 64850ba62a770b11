cadinspect_add_library(NAME cad
  SOURCES
    mesh.cpp
  PUBLIC_DEPS cadinspect::common
  PRIVATE_DEPS cadinspect_occt embree TBB::tbb)
