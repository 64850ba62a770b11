# Tests of acquisition/ (one file per source file). The scan I/O tests link scan_io alone.
cadinspect_add_test(acquisition scan_test SOURCES scan_test.cpp DEPS cadinspect::scan_io)
cadinspect_add_test(acquisition scan_io_test SOURCES scan_io_test.cpp DEPS cadinspect::scan_io)
cadinspect_add_test(acquisition truth_io_test SOURCES truth_io_test.cpp DEPS cadinspect::scan_io)
cadinspect_add_test(acquisition scan_io_hostile_test SOURCES scan_io_hostile_test.cpp DEPS cadinspect::scan_io)
cadinspect_add_test(acquisition sensor_options_test SOURCES sensor_options_test.cpp DEPS cadinspect::acquisition)
cadinspect_add_test(acquisition defect_spec_test SOURCES defect_spec_test.cpp DEPS cadinspect::acquisition)
cadinspect_add_test(acquisition simulator_test SOURCES simulator_test.cpp DEPS cadinspect::acquisition TBB::tbb)
cadinspect_add_test(acquisition scene_simulation_test SOURCES scene_simulation_test.cpp DEPS cadinspect::acquisition)
