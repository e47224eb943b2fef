# SPDX-License-Identifier: MIT
# The `granulartriax` command-line tool (subcommands run, paper, study, strain, pressure, report). Needs CLI11 2 and
# toml++ 3; the strain and report subcommands need CGAL (the strain component) and is left out, with a message, without it.
find_package(CLI11 2 CONFIG REQUIRED)
find_package(tomlplusplus 3 CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_executable(granulartriax_tool
  granulartriax/main.cpp
  granulartriax/pressure_command.cpp
  granulartriax/provenance.cpp
  granulartriax/run_command.cpp
  granulartriax/run_queue.cpp
  granulartriax/run_test.cpp
  granulartriax/study_command.cpp
  granulartriax/study_results.cpp)
# The commit the tool is built from, stamped on what it writes (provenance.cpp): refreshed at
# every build, rewritten only when it changes.
set(_gt_commit_header "${CMAKE_CURRENT_BINARY_DIR}/generated/source_commit.hpp")
add_custom_target(granulartriax_source_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${_gt_commit_header}
          -P ${PROJECT_SOURCE_DIR}/cmake/source_commit.cmake
  BYPRODUCTS ${_gt_commit_header} VERBATIM)
add_dependencies(granulartriax_tool granulartriax_source_commit)
target_include_directories(granulartriax_tool PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
if(GRANULARTRIAX_HAS_CGAL)
  target_sources(granulartriax_tool PRIVATE granulartriax/strain_command.cpp granulartriax/report_command.cpp
                                            granulartriax/results_markdown.cpp granulartriax/realisations.cpp
                                            granulartriax/table_2.cpp)
else()
  message(STATUS "granulartriax tool: CGAL not found, the `strain` subcommand is left out")
endif()
# `report` draws its figures with the scripts of this folder and Debian's python3 (python3-matplotlib):
# installed in share/granulartriax/scripts, found there beside bin/, else in this source tree.
find_program(GRANULARTRIAX_TOOL_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANULARTRIAX_TOOL_PYTHON)
  find_program(GRANULARTRIAX_TOOL_PYTHON python3)
endif()
target_compile_definitions(granulartriax_tool PRIVATE
  GRANULARTRIAX_SOURCE_SCRIPTS="${CMAKE_CURRENT_SOURCE_DIR}"
  $<$<BOOL:${GRANULARTRIAX_TOOL_PYTHON}>:GRANULARTRIAX_PYTHON="${GRANULARTRIAX_TOOL_PYTHON}">)
set_target_properties(granulartriax_tool PROPERTIES OUTPUT_NAME granulartriax)
target_link_libraries(granulartriax_tool PRIVATE granulartriax::strain CLI11::CLI11 tomlplusplus::tomlplusplus Threads::Threads)
if(TARGET granulartriax_project_flags)
  target_link_libraries(granulartriax_tool PRIVATE granulartriax_project_flags)
endif()

if(GRANULARTRIAX_INSTALL)
  install(TARGETS granulartriax_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES figure_support.py plot_triaxial.py plot_strain.py plot_study.py
          DESTINATION ${CMAKE_INSTALL_DATADIR}/granulartriax/scripts)
endif()
