# SPDX-License-Identifier: MIT
# The `granulartriax` command-line tool (subcommands run, paper, strain, pressure). Needs CLI11 2 and
# toml++ 3; the strain subcommand needs CGAL (the strain component) and is left out, with a message, without it.
find_package(CLI11 2 CONFIG REQUIRED)
find_package(tomlplusplus 3 CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_executable(granulartriax_tool
  granulartriax/main.cpp
  granulartriax/pressure_command.cpp
  granulartriax/run_command.cpp)
if(GRANULARTRIAX_HAS_CGAL)
  target_sources(granulartriax_tool PRIVATE granulartriax/strain_command.cpp)
else()
  message(STATUS "granulartriax tool: CGAL not found, the `strain` subcommand is left out")
endif()
set_target_properties(granulartriax_tool PROPERTIES OUTPUT_NAME granulartriax)
target_link_libraries(granulartriax_tool PRIVATE granulartriax::strain CLI11::CLI11 tomlplusplus::tomlplusplus Threads::Threads)
if(TARGET granulartriax_project_flags)
  target_link_libraries(granulartriax_tool PRIVATE granulartriax_project_flags)
endif()

if(GRANULARTRIAX_INSTALL)
  install(TARGETS granulartriax_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
