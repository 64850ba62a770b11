cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's VTK 9.1 config (MPI target) fails to configure without it.
project(cadinspect VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(CADINSPECT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CADINSPECT_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(CADINSPECT_BUILD_GUI "Build the Qt/VTK viewer when Qt 5 and VTK 9 are found" ON)
option(CADINSPECT_FUZZ "Sanitizer build (clang): the libFuzzer targets of fuzz/ and the reader tests, nothing else" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CadinspectTargets)
include(CadinspectDependencies)

# Where tests find fixtures and the shared real data.
set(CADINSPECT_FIXTURE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
set(CADINSPECT_SHARED_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared)

if(CADINSPECT_FUZZ)
  # The second build directory of ./dev.sh test (fuzz/README.md): AddressSanitizer and UBSan
  # on every file, libFuzzer's coverage instrumentation, and only the modules the readers and
  # spec parsers live in.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CADINSPECT_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
                      -fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(common)
  add_subdirectory(cad)
  add_subdirectory(acquisition)
  enable_testing()
  add_subdirectory(tests)  # the test support library; fuzz/ picks the tests
  add_subdirectory(fuzz)
  return()
endif()

# Modules, lowest first; each depends only on those above it in this list.
add_subdirectory(common)
add_subdirectory(cad)
add_subdirectory(acquisition)
add_subdirectory(scene)
add_subdirectory(registration)
add_subdirectory(segmentation)
add_subdirectory(inspect)
add_subdirectory(reports)
add_subdirectory(history)
add_subdirectory(gui)
add_subdirectory(app)
# Fixture generators (make_demo_part).
add_subdirectory(tools)

if(CADINSPECT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CADINSPECT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
