# SPDX-License-Identifier: MIT
# Numbered tutorials, each teaching one concept.
foreach(example 01_two_sphere_impact 02_settle_in_cylinder 03_membrane_tensile 05_custom_confinement)
  add_executable(${example} ${example}/main.cpp)
  target_link_libraries(${example} PRIVATE granulartriax granulartriax_project_flags)
endforeach()

# A user's confinement policy in the triaxial protocol, run at a tiny size: its exit status says
# whether the membrane is in equilibrium under the policy's load and the load is P times the surface.
if(GRANULARTRIAX_BUILD_TESTS)
  enable_testing()
  add_test(NAME "examples: 05_custom_confinement" COMMAND 05_custom_confinement)
  set_tests_properties("examples: 05_custom_confinement" PROPERTIES LABELS "examples" TIMEOUT 300)
endif()
