# The build enforces the layering (cmake/lavender.cmake): a library sees only
# the headers of the libraries it links. Probes, built by the tests: one
# that links lavender_control alone and includes a header of its own
# dependencies must compile, and one that includes a physics header must
# fail with the compiler's "No such file" for exactly that header; the
# campaign sees the loop and the results, the loop no campaign and the
# results no loop.
add_library(layering_probe_declared OBJECT EXCLUDE_FROM_ALL declared_include.cc)
target_link_libraries(layering_probe_declared PRIVATE lavender_control)
add_library(layering_probe_undeclared OBJECT EXCLUDE_FROM_ALL undeclared_include.cc)
target_link_libraries(layering_probe_undeclared PRIVATE lavender_control)

add_test(NAME Layering.ADeclaredIncludeCompiles
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_probe_declared)
add_test(NAME Layering.AnUndeclaredIncludeDoesNotCompile
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_probe_undeclared)
set_tests_properties(Layering.AnUndeclaredIncludeDoesNotCompile PROPERTIES
  PASS_REGULAR_EXPRESSION "lavender/physics/world.h: No such file or directory")

add_library(layering_probe_campaign OBJECT EXCLUDE_FROM_ALL campaign_sees_the_loop.cc)
target_link_libraries(layering_probe_campaign PRIVATE lavender_campaign)
add_library(layering_probe_loop OBJECT EXCLUDE_FROM_ALL loop_sees_no_campaign.cc)
target_link_libraries(layering_probe_loop PRIVATE lavender_sim)
add_library(layering_probe_results OBJECT EXCLUDE_FROM_ALL results_see_no_loop.cc)
target_link_libraries(layering_probe_results PRIVATE lavender_sim_results)
add_test(NAME Layering.TheCampaignSeesTheLoopAndTheResults
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_probe_campaign)
add_test(NAME Layering.TheLoopSeesNoCampaign
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_probe_loop)
set_tests_properties(Layering.TheLoopSeesNoCampaign PROPERTIES
  PASS_REGULAR_EXPRESSION "lavender/campaign/plan.h: No such file or directory")
add_test(NAME Layering.TheResultsSeeNoLoop
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_probe_results)
set_tests_properties(Layering.TheResultsSeeNoLoop PROPERTIES
  PASS_REGULAR_EXPRESSION "lavender/sim/run.h: No such file or directory")
set_tests_properties(Layering.ADeclaredIncludeCompiles Layering.AnUndeclaredIncludeDoesNotCompile
                     Layering.TheCampaignSeesTheLoopAndTheResults Layering.TheLoopSeesNoCampaign
                     Layering.TheResultsSeeNoLoop PROPERTIES
  LABELS layering RESOURCE_LOCK build_tree)
