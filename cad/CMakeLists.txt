cadinspect_add_library(NAME cad
  SOURCES
    analytic_faces.cpp
    cad_model.cpp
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
