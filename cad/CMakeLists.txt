cadinspect_add_library(NAME cad
  SOURCES
    analytic_faces.cpp
    cad_file_check.cpp
    cad_model.cpp
    cad_read_child.cpp
    cad_reader.cpp
    closest_point.cpp
    mesh_faces.cpp
    occt_bspline.cpp
    occt_exact_nurbs.cpp
    occt_face.cpp
    occt_reader.cpp
    occt_surface.cpp
    occt_uv_map.cpp
    tessellation.cpp
    mesh.cpp
    mesh_io.cpp
    mesh_io_ply_obj.cpp
    mesh_io_write.cpp
    model_cache.cpp
    nurbs_surface.cpp
    prepared_face.cpp
    projection.cpp
    trim_region.cpp
    primitive_fit.cpp
  PUBLIC_DEPS cadinspect::common
  PRIVATE_DEPS cadinspect_occt embree TBB::tbb)

# The child process every IGES/STEP read runs in (cad_read_child.h), so that a crash or a hang
# of OpenCASCADE stays out of the reading program. It is looked for next to the running
# executable, so it is built where cadinspect and cadinspect-view are.
add_executable(cadinspect-read-cad read_cad_main.cpp)
target_link_libraries(cadinspect-read-cad PRIVATE cadinspect::cad)
set_target_properties(cadinspect-read-cad PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/app)
