# SPDX-License-Identifier: MIT
# granulartriax: header-only C++20 DEM library for triaxial tests on granular assemblies.
cmake_minimum_required(VERSION 3.25)
project(granulartriax VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "DEM simulation of triaxial tests on granular assemblies")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Tests, examples, the tool and install default ON only for the top-level project;
# benchmarks are opt-in (they take minutes), the strain component needs CGAL.
option(GRANULARTRIAX_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(GRANULARTRIAX_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(GRANULARTRIAX_BUILD_TOOLS "Build the granulartriax command-line tool (needs CLI11)" ${PROJECT_IS_TOP_LEVEL})
option(GRANULARTRIAX_BUILD_BENCH "Build the micro-benchmarks" OFF)
option(GRANULARTRIAX_BUILD_FUZZ "Build the libFuzzer targets of the readers (needs clang++ and libFuzzer)" OFF)
option(GRANULARTRIAX_PACKAGE_TESTS "With the tests: the packaging tests (install, consumers, header checks)" ON)
option(GRANULARTRIAX_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(GRANULARTRIAX_WERROR "Treat warnings as errors (CI)" OFF)
option(GRANULARTRIAX_OPENMP "Use OpenMP threads in the examples, tests and benchmarks" ON)
option(GRANULARTRIAX_NATIVE "Compile examples, tests and benchmarks for this CPU (-march=native)" OFF)
set(GRANULARTRIAX_SANITIZE "" CACHE STRING "Sanitizers for tests and examples, e.g. address,undefined")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# One source for the version: project(VERSION) -> core/version.hpp.
set(GRANULARTRIAX_GENERATED_INCLUDE "${PROJECT_BINARY_DIR}/include")
configure_file(cmake/version.hpp.in
               "${GRANULARTRIAX_GENERATED_INCLUDE}/granulartriax/core/version.hpp" @ONLY)

add_library(granulartriax INTERFACE)
add_library(granulartriax::granulartriax ALIAS granulartriax)
target_compile_features(granulartriax INTERFACE cxx_std_20)
target_include_directories(granulartriax INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${GRANULARTRIAX_GENERATED_INCLUDE}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(granulartriax INTERFACE Eigen3::Eigen)

# Component `strain`: the Delaunay strain estimators, which need CGAL 5.5 (header-only).
find_package(CGAL 5.5 QUIET)
add_library(granulartriax_strain INTERFACE)
add_library(granulartriax::strain ALIAS granulartriax_strain)
set_target_properties(granulartriax_strain PROPERTIES EXPORT_NAME strain)
target_link_libraries(granulartriax_strain INTERFACE granulartriax)
if(CGAL_FOUND)
  # Build tree only: the installed config adds CGAL when the component is asked for.
  target_link_libraries(granulartriax_strain INTERFACE $<BUILD_INTERFACE:CGAL::CGAL>)
  target_compile_definitions(granulartriax_strain INTERFACE
                             $<BUILD_INTERFACE:GRANULARTRIAX_HAS_CGAL=1>)
endif()
set(GRANULARTRIAX_HAS_CGAL ${CGAL_FOUND})

# Build-tree export, so that FetchContent and export(PACKAGE) users find the targets.
export(TARGETS granulartriax granulartriax_strain NAMESPACE granulartriax::
       FILE "${PROJECT_BINARY_DIR}/granulartriaxTargets.cmake")

if(GRANULARTRIAX_INSTALL)
  set(GRANULARTRIAX_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/granulartriax")
  install(DIRECTORY include/granulartriax TYPE INCLUDE)
  install(FILES "${GRANULARTRIAX_GENERATED_INCLUDE}/granulartriax/core/version.hpp"
          DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/granulartriax/core")
  install(TARGETS granulartriax granulartriax_strain EXPORT granulartriaxTargets)
  install(EXPORT granulartriaxTargets NAMESPACE granulartriax::
          DESTINATION "${GRANULARTRIAX_CMAKE_DIR}")
  configure_package_config_file(cmake/granulartriaxConfig.cmake.in
    "${PROJECT_BINARY_DIR}/granulartriaxConfig.cmake"
    INSTALL_DESTINATION "${GRANULARTRIAX_CMAKE_DIR}")
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/granulartriaxConfigVersion.cmake"
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES "${PROJECT_BINARY_DIR}/granulartriaxConfig.cmake"
                "${PROJECT_BINARY_DIR}/granulartriaxConfigVersion.cmake"
          DESTINATION "${GRANULARTRIAX_CMAKE_DIR}")
endif()

if(GRANULARTRIAX_BUILD_TESTS OR GRANULARTRIAX_BUILD_EXAMPLES OR GRANULARTRIAX_BUILD_BENCH
   OR GRANULARTRIAX_BUILD_TOOLS)
  include(cmake/granulartriax_warnings.cmake)
endif()
if(GRANULARTRIAX_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GRANULARTRIAX_BUILD_TOOLS)
  add_subdirectory(tools)
  if(GRANULARTRIAX_BUILD_EXAMPLES)
    include(cmake/main_job.cmake)
  endif()
endif()
if(GRANULARTRIAX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GRANULARTRIAX_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(GRANULARTRIAX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
