# Tests of inspect/ (one file per source file).
cadinspect_add_test(inspect face_statistics_test SOURCES face_statistics_test.cpp DEPS cadinspect::inspect)
cadinspect_add_test(inspect form_fit_test SOURCES form_fit_test.cpp DEPS cadinspect::inspect)
cadinspect_add_test(inspect tolerance_spec_test SOURCES tolerance_spec_test.cpp DEPS cadinspect::inspect)
cadinspect_add_test(inspect verdict_test SOURCES verdict_test.cpp DEPS cadinspect::inspect)
cadinspect_add_test(inspect inspection_test SOURCES inspection_test.cpp DEPS cadinspect::inspect)
