# Tests of history/ (one file per source file). The PostgreSQL cases start a real server
# (tests/testing/servers.h).
cadinspect_add_test(history file_digest_test SOURCES file_digest_test.cpp DEPS cadinspect::history)
cadinspect_add_test(history history_schema_test SOURCES history_schema_test.cpp DEPS cadinspect::history)
cadinspect_add_test(history history_store_test SOURCES history_store_test.cpp DEPS cadinspect::history)
cadinspect_add_test(history spc_test SOURCES spc_test.cpp DEPS cadinspect::history)
