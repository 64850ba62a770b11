# Tests of cad/ (one file per source file).
cadinspect_add_test(cad primitive_fit_test SOURCES primitive_fit_test.cpp DEPS cadinspect::cad)
cadinspect_add_test(cad nurbs_surface_test SOURCES nurbs_surface_test.cpp DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad tessellation_test SOURCES tessellation_test.cpp occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad occt_reader_test SOURCES occt_reader_test.cpp occt_model_checks.cpp occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad occt_reader_ap242_test SOURCES occt_reader_ap242_test.cpp occt_model_checks.cpp
  DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad analytic_faces_test SOURCES analytic_faces_test.cpp DEPS cadinspect::cad)
cadinspect_add_test(cad trim_region_test SOURCES trim_region_test.cpp DEPS cadinspect::cad)
cadinspect_add_test(cad closest_point_test SOURCES closest_point_test.cpp DEPS cadinspect::cad)
cadinspect_add_test(cad projection_test SOURCES projection_test.cpp DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad mesh_faces_test SOURCES mesh_faces_test.cpp occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad mesh_io_test SOURCES mesh_io_test.cpp DEPS cadinspect::cad)
cadinspect_add_test(cad cad_reader_test SOURCES cad_reader_test.cpp occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad model_cache_test SOURCES model_cache_test.cpp occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad occt_uv_map_test SOURCES occt_uv_map_test.cpp DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad occt_face_test SOURCES occt_face_test.cpp DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad occt_bspline_test SOURCES occt_bspline_test.cpp DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad occt_surface_test SOURCES occt_surface_test.cpp DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad cad_file_check_test SOURCES cad_file_check_test.cpp occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt)
cadinspect_add_test(cad cad_read_child_test SOURCES cad_read_child_test.cpp occt_test_shapes.cpp
  DEPS cadinspect::cad cadinspect_occt)
