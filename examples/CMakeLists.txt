# SPDX-License-Identifier: MIT
# Numbered tutorials, each teaching one concept.
foreach(example 01_two_sphere_impact 02_settle_in_cylinder)
  add_executable(${example} ${example}/main.cpp)
  target_link_libraries(${example} PRIVATE granulartriax granulartriax_project_flags)
endforeach()

# The main job, until the paper's triaxial test exists: the most complete example.
add_custom_target(main_job
  COMMAND 01_two_sphere_impact
  COMMAND 02_settle_in_cylinder 2000 ${PROJECT_BINARY_DIR}/settled_packing
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR} USES_TERMINAL
  COMMENT "Running the main job (examples 01 and 02)")
