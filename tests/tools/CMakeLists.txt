# SPDX-License-Identifier: MIT
# Tests of the command-line tool: test_tools runs the built `granulartriax` on files it generates
# and on the malformed files of data/, and checks outputs, messages and exit statuses.
find_package(Catch2 2.13 REQUIRED)
include(Catch)
find_package(CLI11 2 CONFIG REQUIRED)
find_package(tomlplusplus 3 CONFIG REQUIRED)
add_executable(test_tools main.cpp test_cli.cpp test_configs.cpp test_input_bounds.cpp test_output_folders.cpp test_report.cpp
                          test_resume.cpp test_study.cpp)
# test_configs.cpp reads the tool's own config code (tools/granulartriax/run_config.hpp, config_reader.hpp).
target_link_libraries(test_tools PRIVATE granulartriax Catch2::Catch2 CLI11::CLI11 tomlplusplus::tomlplusplus)
if(TARGET granulartriax_project_flags)
  target_link_libraries(test_tools PRIVATE granulartriax_project_flags)
endif()
if(GRANULARTRIAX_HAS_CGAL)
  set(_gt_tool_has_strain 1)
else()
  set(_gt_tool_has_strain 0)
endif()
target_compile_definitions(test_tools PRIVATE
  "GRANULARTRIAX_TOOL=\"$<TARGET_FILE:granulartriax_tool>\""
  "GRANULARTRIAX_TOOL_DATA=\"${CMAKE_CURRENT_SOURCE_DIR}/data\""
  "GRANULARTRIAX_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\""
  GRANULARTRIAX_TOOL_HAS_STRAIN=${_gt_tool_has_strain})
add_dependencies(test_tools granulartriax_tool)
catch_discover_tests(test_tools TEST_PREFIX "tools: " EXTRA_ARGS -w NoTests PROPERTIES LABELS tools
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
