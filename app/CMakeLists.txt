cadinspect_add_library(NAME app
  SOURCES
    command_line.cpp
    commands.cpp
    info_command.cpp
  PUBLIC_DEPS cadinspect::inspect
  PRIVATE_DEPS CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(cadinspect main.cpp)
target_link_libraries(cadinspect PRIVATE cadinspect::app)
