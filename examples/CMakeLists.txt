# SPDX-License-Identifier: MIT
# Numbered tutorials, each teaching one concept; 04 and 05 are the extension points a user copies
# (a contact sub-model of their own, a confinement policy of their own).
foreach(example 01_two_sphere_impact 02_settle_in_cylinder 03_membrane_tensile 04_custom_contact_model
                05_custom_confinement)
  add_executable(${example} ${example}/main.cpp)
  target_link_libraries(${example} PRIVATE granulartriax granulartriax_project_flags)
endforeach()

# Examples that check themselves against values from outside the code run in the test suite:
# exit status 0 is a pass. 04: a user's linear spring-dashpot law against the analytic contact
# time and restitution. 05: a user's confinement policy in the triaxial protocol at a tiny size,
# the membrane in equilibrium under the policy's load and the load P times the surface.
# (enable_testing() here too: this directory is read before the top level enables it.)
if(GRANULARTRIAX_BUILD_TESTS)
  enable_testing()
  add_test(NAME "examples: 04_custom_contact_model" COMMAND 04_custom_contact_model)
  set_tests_properties("examples: 04_custom_contact_model" PROPERTIES LABELS "numeric;examples")
  add_test(NAME "examples: 05_custom_confinement" COMMAND 05_custom_confinement)
  set_tests_properties("examples: 05_custom_confinement" PROPERTIES LABELS "examples" TIMEOUT 300)
endif()
