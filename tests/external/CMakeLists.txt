# The wire format and the child process (src/external).
lavender_test(external_test SOURCES wire_test.cc peer_test.cc DEPS lavender_external GTest::gmock)

# External controllers through the real program: lockstep, faults, planning.
lavender_test(external_cli_test SOURCES external_cli_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(external_cli_test PRIVATE LAVENDER_EXAMPLE_CONTROLLER="$<TARGET_FILE:lavender_example_controller>")
add_dependencies(external_cli_test lavender_example_controller)
