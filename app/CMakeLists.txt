cadinspect_add_library(NAME app
  SOURCES
    command_line.cpp
    commands.cpp
    deviation_command.cpp
    info_command.cpp
    inspect_command.cpp
    register_command.cpp
    report_command.cpp
    segment_command.cpp
    simulate_command.cpp
    view_command.cpp
  PUBLIC_DEPS cadinspect::inspect cadinspect::reports
  PRIVATE_DEPS CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)

# The viewer links in only when gui/ was built (Qt 5 and VTK 9 found).
if(TARGET cadinspect::gui)
  target_link_libraries(cadinspect_app PRIVATE cadinspect::gui)
  target_compile_definitions(cadinspect_app PRIVATE CADINSPECT_HAVE_GUI)
endif()

add_executable(cadinspect main.cpp)
target_link_libraries(cadinspect PRIVATE cadinspect::app)
