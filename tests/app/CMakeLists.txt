cadinspect_add_test(app commands_test SOURCES commands_test.cpp DEPS cadinspect::app)
