# The viewer is optional: built only when Qt 5 and VTK 9 (with its Qt module) are found.
if(NOT CADINSPECT_BUILD_GUI)
  message(STATUS "cadinspect: GUI disabled (CADINSPECT_BUILD_GUI=OFF)")
  return()
endif()
find_package(Qt5 QUIET COMPONENTS Widgets)
find_package(VTK 9 QUIET COMPONENTS GUISupportQt RenderingOpenGL2 RenderingCore InteractionStyle)
if(NOT Qt5_FOUND OR NOT VTK_FOUND)
  message(STATUS "cadinspect: GUI skipped (Qt5 found: ${Qt5_FOUND}, VTK found: ${VTK_FOUND})")
  return()
endif()
set(CADINSPECT_HAVE_GUI ON PARENT_SCOPE)
cadinspect_add_library(NAME gui
  PUBLIC_DEPS cadinspect::reports)
