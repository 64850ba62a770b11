# Two libraries. scan_io: the Scan and its files (PLY, PCD, XYZ, the simulator's truth files),
# on common alone, so a program that only reads and writes scans links no OpenCASCADE or
# Embree. acquisition: the laser scanner simulator and defect injection, on cad.
cadinspect_add_library(NAME scan_io
  SOURCES
    scan.cpp
    scan_io.cpp
    pcd_io.cpp
    xyz_io.cpp
    truth_io.cpp
  PUBLIC_DEPS cadinspect::common
  PRIVATE_DEPS TBB::tbb nlohmann_json::nlohmann_json)

cadinspect_add_library(NAME acquisition
  SOURCES
    scan_plan.cpp
    defect_spec.cpp
    sensor_options.cpp
    simulator.cpp
    simulator_summary.cpp
    yaml_fields.cpp
  PUBLIC_DEPS cadinspect::common cadinspect::cad cadinspect::scan_io
  PRIVATE_DEPS yaml-cpp TBB::tbb)
