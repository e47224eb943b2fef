# SPDX-License-Identifier: MIT
# Numbered tutorials, each teaching one concept.
foreach(example 01_two_sphere_impact 02_settle_in_cylinder 03_membrane_tensile)
  add_executable(${example} ${example}/main.cpp)
  target_link_libraries(${example} PRIVATE granulartriax granulartriax_project_flags)
endforeach()

# The main job, until the paper's triaxial test exists: the most complete example.
# Debian's python3 (with python3-matplotlib), not whatever python3 comes first on PATH.
find_program(GRANULARTRIAX_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GRANULARTRIAX_PYTHON)
  find_program(GRANULARTRIAX_PYTHON python3 REQUIRED)
endif()
add_custom_target(main_job
  COMMAND 01_two_sphere_impact
  COMMAND 02_settle_in_cylinder 2000 ${PROJECT_BINARY_DIR}/settled_packing
  COMMAND ${GRANULARTRIAX_PYTHON} ${PROJECT_SOURCE_DIR}/tools/plot_snapshot.py
          ${PROJECT_BINARY_DIR}/settled_packing.csv ${PROJECT_BINARY_DIR}/settled_packing.png
          --title "2,000 glass beads (3 mm) settled in the 38 mm mould"
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR} USES_TERMINAL VERBATIM
  COMMENT "Running the main job (examples 01 and 02)")
