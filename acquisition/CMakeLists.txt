cadinspect_add_library(NAME acquisition
  SOURCES
    scan.cpp
    scan_plan.cpp
    scan_io.cpp
    pcd_io.cpp
    xyz_io.cpp
    defect_spec.cpp
    sensor_options.cpp
    simulator.cpp
    simulator_summary.cpp
    truth_io.cpp
    yaml_fields.cpp
  PUBLIC_DEPS cadinspect::common cadinspect::cad
  PRIVATE_DEPS yaml-cpp TBB::tbb nlohmann_json::nlohmann_json)
