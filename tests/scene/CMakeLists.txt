# Tests of scene/ (one file per source file).
cadinspect_add_test(scene noise_estimate_test SOURCES noise_estimate_test.cpp DEPS cadinspect::scene)
cadinspect_add_test(scene scene_preprocessing_test SOURCES scene_preprocessing_test.cpp DEPS cadinspect::scene)
