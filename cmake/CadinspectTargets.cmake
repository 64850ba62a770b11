# The two helpers every target of the project is declared with.

# cadinspect_add_library(NAME module SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Declares library cadinspect_<module> with alias cadinspect::<module>. The include root is
# the project root, so headers are included as "cad/nurbs_surface.h".
function(cadinspect_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target cadinspect_${ARG_NAME})
  if(NOT ARG_SOURCES)
    # A module that holds nothing yet still exists, so the layering is declared.
    add_library(${target} INTERFACE)
    add_library(cadinspect::${ARG_NAME} ALIAS ${target})
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
    return()
  endif()
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(cadinspect::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# cadinspect_add_test(module file SOURCES ... [DEPS ...] [LABELS ...])
# Declares test executable <module>_<file> and CTest test "<module>/<file>". Tests read CAD
# files afresh (CADINSPECT_CACHE_DIR=off) unless they name a model cache themselves, IGES/STEP
# files in the child process cadinspect-read-cad (CADINSPECT_CAD_READER).
function(cadinspect_add_test module file)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  set(target ${module}_${file})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE cadinspect::testing ${ARG_DEPS})
  add_dependencies(${target} cadinspect-read-cad)
  add_test(NAME ${module}/${file} COMMAND ${target})
  set(env "CADINSPECT_FIXTURE_DIR=${CADINSPECT_FIXTURE_DIR}" "CADINSPECT_SHARED_DIR=${CADINSPECT_SHARED_DIR}"
      "CADINSPECT_CAD_READER=$<TARGET_FILE:cadinspect-read-cad>" "CADINSPECT_CACHE_DIR=off")
  if(TARGET cadinspect)  # not in the sanitizer build (fuzz/), which has no app/
    list(APPEND env "CADINSPECT_BIN=$<TARGET_FILE:cadinspect>")
  endif()
  set_tests_properties(${module}/${file} PROPERTIES ENVIRONMENT "${env}" LABELS "${module};${ARG_LABELS}")
endfunction()
