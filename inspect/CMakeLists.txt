cadinspect_add_library(NAME inspect
  SOURCES
    face_inspection.cpp
    face_statistics.cpp
    form_fit.cpp
    inspection.cpp
    inspection_files.cpp
    inspection_options.cpp
    inspection_result.cpp
    outlier_rules.cpp
    part_statistics.cpp
    point_records.cpp
    tolerance_spec.cpp
    verdict.cpp
  PUBLIC_DEPS cadinspect::common cadinspect::cad cadinspect::acquisition cadinspect::registration
              cadinspect::segmentation
  PRIVATE_DEPS yaml-cpp TBB::tbb)
