cadinspect_add_library(NAME segmentation
  SOURCES
    face_candidates.cpp
    face_coverage.cpp
    label_counts.cpp
    labelling.cpp
    labelling_types.cpp
    local_surface.cpp
    plane_costs.cpp
    quadric_fit.cpp
  PUBLIC_DEPS cadinspect::common cadinspect::cad cadinspect::acquisition
  PRIVATE_DEPS TBB::tbb)
