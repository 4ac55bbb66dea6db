# The build enforces the layering (cmake/lavender.cmake): a library sees only
# the headers of the libraries it links. Two probes, built by the tests, link
# lavender_control alone: one includes a header of its own dependencies and
# must compile; the other includes a physics header and must fail with the
# compiler's "No such file" for exactly that header.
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
set_tests_properties(Layering.ADeclaredIncludeCompiles Layering.AnUndeclaredIncludeDoesNotCompile PROPERTIES
  LABELS layering RESOURCE_LOCK build_tree)
