cadinspect_add_library(NAME app
  SOURCES
    batch_command.cpp
    batch_manifest.cpp
    batch_runner.cpp
    command_line.cpp
    commands.cpp
    deviation_command.cpp
    info_command.cpp
    inspect_command.cpp
    inspection_outputs.cpp
    register_command.cpp
    report_command.cpp
    scene_flags.cpp
    segment_command.cpp
    simulate_command.cpp
    spc_command.cpp
    view_command.cpp
  PUBLIC_DEPS cadinspect::inspect cadinspect::reports cadinspect::history
  PRIVATE_DEPS CLI11::CLI11 yaml-cpp nlohmann_json::nlohmann_json TBB::tbb)

add_executable(cadinspect main.cpp)
target_link_libraries(cadinspect PRIVATE cadinspect::app)
# IGES/STEP files are read in the child process cadinspect-read-cad (cad/CMakeLists.txt).
add_dependencies(cadinspect cadinspect-read-cad)

# The viewer is its own executable, built only when gui/ was (Qt 5 and VTK 9 found);
# `cadinspect view` starts it (view_command.cpp).
if(TARGET cadinspect::gui)
  add_executable(cadinspect-view viewer_main.cpp)
  target_link_libraries(cadinspect-view PRIVATE cadinspect::app cadinspect::gui CLI11::CLI11)
  add_dependencies(cadinspect cadinspect-view)
endif()
