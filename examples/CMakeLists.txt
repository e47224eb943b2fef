# SPDX-License-Identifier: MIT
# Numbered tutorials, each teaching one concept.
foreach(example 01_two_sphere_impact 02_settle_in_cylinder 03_membrane_tensile 04_custom_contact_model)
  add_executable(${example} ${example}/main.cpp)
  target_link_libraries(${example} PRIVATE granulartriax granulartriax_project_flags)
endforeach()

# Examples that check themselves against analytic values run in the test suite: exit status 0 is
# a pass. (enable_testing() here too: this directory is read before the top level enables it.)
if(GRANULARTRIAX_BUILD_TESTS)
  enable_testing()
  add_test(NAME examples/04_custom_contact_model COMMAND 04_custom_contact_model)
  set_tests_properties(examples/04_custom_contact_model PROPERTIES LABELS "numeric;examples")
endif()
