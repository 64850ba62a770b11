cadinspect_add_library(NAME reports
  PUBLIC_DEPS cadinspect::inspect)
