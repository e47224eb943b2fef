# SPDX-License-Identifier: MIT
# Tests of the packaging, labelled `package`:
#  - every public header compiles on its own (built with the project: a failure stops the build);
#  - a two-translation-unit link test that catches a missing `inline`;
#  - a consumer project outside the tree, against a real `cmake --install` into a temporary
#    prefix, through find_package with and without COMPONENTS strain, and through add_subdirectory;
#  - the README's "Use it from your project" blocks, extracted, built and run.

# (d) Every public header on its own, twice (include guards), in a TU of its own.
file(GLOB_RECURSE public_headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/granulartriax/*.hpp)
set(core_tus "")
set(strain_tus "")
foreach(header IN LISTS public_headers)
  if(header MATCHES "/detail/")
    continue() # detail headers refuse to be included on their own, by design
  endif()
  string(MAKE_C_IDENTIFIER "${header}" stem)
  set(tu "${CMAKE_CURRENT_BINARY_DIR}/headers/${stem}.cpp")
  file(CONFIGURE OUTPUT "${tu}" CONTENT "#include <${header}>\n#include <${header}>\n")
  if(header MATCHES "^granulartriax/(strain|analysis)/")
    list(APPEND strain_tus "${tu}")
  else()
    list(APPEND core_tus "${tu}")
  endif()
endforeach()
add_library(granulartriax_header_check OBJECT ${core_tus})
target_link_libraries(granulartriax_header_check PRIVATE granulartriax granulartriax_project_flags)
if(GRANULARTRIAX_HAS_CGAL AND strain_tus)
  add_library(granulartriax_header_check_strain OBJECT ${strain_tus})
  target_link_libraries(granulartriax_header_check_strain PRIVATE granulartriax::strain granulartriax_project_flags)
endif()
add_test(NAME "package: every public header compiles on its own"
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target granulartriax_header_check)
set_tests_properties("package: every public header compiles on its own" PROPERTIES LABELS package)

# (c) Two TUs including everything, linked together: a missing `inline` is a duplicate symbol.
add_executable(granulartriax_odr_link odr/first.cpp odr/second.cpp)
target_link_libraries(granulartriax_odr_link PRIVATE granulartriax granulartriax_project_flags)
add_test(NAME "package: two translation units link (ODR)" COMMAND granulartriax_odr_link)
set_tests_properties("package: two translation units link (ODR)" PROPERTIES LABELS package)

# (a, b) Consumers outside the tree. The install goes into a prefix inside the build folder.
set(prefix "${CMAKE_CURRENT_BINARY_DIR}/install-prefix")
add_test(NAME "package: install into a temporary prefix"
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DPREFIX=${prefix}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_prefix.cmake)
set_tests_properties("package: install into a temporary prefix" PROPERTIES
                     FIXTURES_SETUP granulartriax_installed LABELS package)

# NO_BUILD_TYPE configures the consumer as the README's commands do, without CMAKE_BUILD_TYPE;
# the others are built Release.
function(granulartriax_consumer_test name)
  cmake_parse_arguments(ARG "NO_BUILD_TYPE" "SOURCE;EXPECT_FAIL;RUN" "ARGS" ${ARGN})
  set(build_type Release)
  if(ARG_NO_BUILD_TYPE)
    set(build_type "")
  endif()
  set(bin "${CMAKE_CURRENT_BINARY_DIR}/consumers/${name}")
  string(REPLACE ";" "|" args "${ARG_ARGS}")
  add_test(NAME "package: ${name}"
           COMMAND ${CMAKE_COMMAND} -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
                   -DSOURCE=${ARG_SOURCE} -DBINARY=${bin} -DPREFIX=${prefix} "-DARGS=${args}"
                   "-DEXPECT_FAIL=${ARG_EXPECT_FAIL}" -DRUN=${ARG_RUN} "-DBUILD_TYPE=${build_type}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
  set_tests_properties("package: ${name}" PROPERTIES FIXTURES_REQUIRED granulartriax_installed
                       LABELS package)
endfunction()

set(consumer ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
granulartriax_consumer_test("find_package core" SOURCE ${consumer} RUN consumer
  ARGS -DCONSUMER_WITH_STRAIN=OFF)
# A plain find_package must never look for CGAL: CGAL_DIR points at a config that fails if read.
granulartriax_consumer_test("find_package core never looks for CGAL" SOURCE ${consumer} RUN consumer
  ARGS -DCONSUMER_WITH_STRAIN=OFF -DCGAL_DIR=${CMAKE_CURRENT_SOURCE_DIR}/cgal_trap)
if(GRANULARTRIAX_HAS_CGAL)
  granulartriax_consumer_test("find_package COMPONENTS strain" SOURCE ${consumer} RUN consumer
    ARGS -DCONSUMER_WITH_STRAIN=ON)
endif()
granulartriax_consumer_test("find_package COMPONENTS strain without CGAL fails clearly"
  SOURCE ${consumer} EXPECT_FAIL "component 'strain' needs CGAL"
  ARGS -DCONSUMER_WITH_STRAIN=ON -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON)
granulartriax_consumer_test("add_subdirectory" SOURCE ${consumer} RUN consumer
  ARGS -DCONSUMER_WITH_STRAIN=${GRANULARTRIAX_HAS_CGAL} -DCONSUMER_ADD_SUBDIRECTORY=${PROJECT_SOURCE_DIR})

# The README's consumer, extracted from README.md so that the README cannot rot.
set(readme_consumer "${CMAKE_CURRENT_BINARY_DIR}/readme-consumer")
add_test(NAME "package: README consumer extracted"
         COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DOUT=${readme_consumer}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/extract_readme.cmake)
set_tests_properties("package: README consumer extracted" PROPERTIES
                     FIXTURES_SETUP granulartriax_readme LABELS package)
# Configured as a user copies the README's commands: no build type on the command line, so the
# consumer's own default has to make it fast. Built unoptimised it ran for more than 8 minutes;
# Release builds and runs it in well under one, so the timeout catches a lost default.
granulartriax_consumer_test("README consumer builds and runs" SOURCE ${readme_consumer} RUN my_triaxial NO_BUILD_TYPE)
set_tests_properties("package: README consumer builds and runs" PROPERTIES
                     FIXTURES_REQUIRED "granulartriax_installed;granulartriax_readme" TIMEOUT 300)
