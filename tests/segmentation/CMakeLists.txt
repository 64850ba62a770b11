# Tests of segmentation/ (one file per source file).
cadinspect_add_test(segmentation local_surface_test SOURCES local_surface_test.cpp DEPS cadinspect::segmentation)
cadinspect_add_test(segmentation plane_costs_test SOURCES plane_costs_test.cpp DEPS cadinspect::segmentation)
cadinspect_add_test(segmentation face_coverage_test SOURCES face_coverage_test.cpp DEPS cadinspect::segmentation)
cadinspect_add_test(segmentation labelling_test SOURCES labelling_test.cpp test_parts.cpp
  DEPS cadinspect::segmentation)
cadinspect_add_test(segmentation labelling_demo_test SOURCES labelling_demo_test.cpp labelling_figures.cpp
  DEPS cadinspect::segmentation TBB::tbb)
cadinspect_add_test(segmentation labelling_real_test SOURCES labelling_real_test.cpp labelling_figures.cpp
  DEPS cadinspect::segmentation TBB::tbb)
cadinspect_add_test(segmentation labelling_figures_test SOURCES labelling_figures_test.cpp labelling_figures.cpp
  test_parts.cpp DEPS cadinspect::segmentation TBB::tbb)
