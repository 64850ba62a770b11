# Third-party packages, all from Debian (see README "Packages").
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenCASCADE REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(PNG REQUIRED)
find_package(nanoflann REQUIRED)
# history/: the inspection database (SQLite embedded, PostgreSQL through libpq) and SHA-256.
find_package(SQLite3 REQUIRED)
find_package(PostgreSQL REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)

# libharu has no CMake config in Debian.
find_library(HPDF_LIBRARY NAMES hpdf REQUIRED)
find_path(HPDF_INCLUDE_DIR hpdf.h REQUIRED)
add_library(cadinspect_hpdf INTERFACE)
target_link_libraries(cadinspect_hpdf INTERFACE ${HPDF_LIBRARY})
target_include_directories(cadinspect_hpdf INTERFACE ${HPDF_INCLUDE_DIR})

# OpenCASCADE toolkits used by cad/ (IGES/STEP reading, conversion, meshing).
set(CADINSPECT_OCCT_LIBS TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKGeomAlgo TKTopAlgo
    TKShHealing TKMesh TKPrim TKBO TKXSBase TKIGES TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209
    TKBool TKFillet TKOffset)
add_library(cadinspect_occt INTERFACE)
target_link_libraries(cadinspect_occt INTERFACE ${CADINSPECT_OCCT_LIBS})
target_include_directories(cadinspect_occt INTERFACE ${OpenCASCADE_INCLUDE_DIR})
# Debian builds OpenCASCADE with it: OCC_CATCH_SIGNALS then turns a signal caught by its
# handlers (OSD::SetSignal) into a C++ exception at the nearest such block.
target_compile_definitions(cadinspect_occt INTERFACE OCC_CONVERT_SIGNALS)

if(CADINSPECT_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(CADINSPECT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
