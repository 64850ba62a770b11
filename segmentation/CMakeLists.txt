cadinspect_add_library(NAME segmentation
  PUBLIC_DEPS cadinspect::common cadinspect::cad cadinspect::acquisition)
