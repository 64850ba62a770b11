# The viewer is optional: built only when Qt 5 and VTK 9 (with its Qt module) are found.
if(NOT CADINSPECT_BUILD_GUI)
  message(STATUS "cadinspect: GUI disabled (CADINSPECT_BUILD_GUI=OFF)")
  return()
endif()
find_package(Qt5 QUIET COMPONENTS Widgets)
find_package(VTK 9 QUIET COMPONENTS CommonCore CommonDataModel RenderingCore RenderingOpenGL2
             InteractionStyle GUISupportQt FiltersCore)
if(NOT Qt5_FOUND OR NOT VTK_FOUND)
  message(STATUS "cadinspect: GUI skipped (Qt5 found: ${Qt5_FOUND}, VTK found: ${VTK_FOUND})")
  return()
endif()
message(STATUS "cadinspect: GUI enabled (Qt ${Qt5_VERSION}, VTK ${VTK_VERSION})")
cadinspect_add_library(NAME gui
  SOURCES
    face_history.cpp
    interactive_level.cpp
    legend_widget.cpp
    main_window.cpp
    measure_interaction.cpp
    scene.cpp
    view_state.cpp
    viewer.cpp
  PUBLIC_DEPS cadinspect::reports cadinspect::history Qt5::Widgets
  PRIVATE_DEPS ${VTK_LIBRARIES} TBB::tbb)
vtk_module_autoinit(TARGETS cadinspect_gui MODULES ${VTK_LIBRARIES})
