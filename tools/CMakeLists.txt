# Developer tools: fixture generators, never part of the library.
add_executable(make_demo_part make_demo_part.cpp)
target_link_libraries(make_demo_part PRIVATE cadinspect::common cadinspect_occt)
target_compile_options(make_demo_part PRIVATE -Wno-deprecated-declarations -Wno-deprecated-enum-enum-conversion)
