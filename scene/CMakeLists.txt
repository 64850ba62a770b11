cadinspect_add_library(NAME scene
  SOURCES
    crop.cpp
    euclidean_clusters.cpp
    noise_estimate.cpp
    outlier_filter.cpp
    scene_options.cpp
    scene_preprocessing.cpp
    scene_reason.cpp
    support_plane.cpp
    voxel_grid.cpp
  PUBLIC_DEPS cadinspect::common cadinspect::acquisition
  PRIVATE_DEPS yaml-cpp TBB::tbb)
