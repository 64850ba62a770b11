cadinspect_add_library(NAME registration
  PUBLIC_DEPS cadinspect::common cadinspect::cad cadinspect::acquisition)
