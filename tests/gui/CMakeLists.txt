# Tests of gui/ (only when the viewer is built).
if(NOT TARGET cadinspect::gui)
  return()
endif()
add_library(cadinspect_gui_test_data STATIC synthetic_result.cpp)
target_link_libraries(cadinspect_gui_test_data PUBLIC cadinspect::inspect)
target_include_directories(cadinspect_gui_test_data PUBLIC ${PROJECT_SOURCE_DIR})
cadinspect_add_test(gui view_state_test SOURCES view_state_test.cpp DEPS cadinspect::gui cadinspect_gui_test_data)
cadinspect_add_test(gui viewer_screenshot_test SOURCES viewer_screenshot_test.cpp
  DEPS cadinspect::gui cadinspect_gui_test_data)
# The interactive level's VTK side (decimation) is tested on VTK data directly.
find_package(VTK 9 QUIET COMPONENTS CommonCore CommonDataModel)
cadinspect_add_test(gui interactive_level_test SOURCES interactive_level_test.cpp
  DEPS cadinspect::gui cadinspect_gui_test_data ${VTK_LIBRARIES})
