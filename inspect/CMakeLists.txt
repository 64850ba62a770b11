cadinspect_add_library(NAME inspect
  PUBLIC_DEPS cadinspect::common cadinspect::cad cadinspect::acquisition cadinspect::registration
              cadinspect::segmentation)
