# SPDX-License-Identifier: MIT
# Numbered tutorials, each teaching one concept.
foreach(example 01_two_sphere_impact 02_settle_in_cylinder 03_membrane_tensile)
  add_executable(${example} ${example}/main.cpp)
  target_link_libraries(${example} PRIVATE granulartriax granulartriax_project_flags)
endforeach()

