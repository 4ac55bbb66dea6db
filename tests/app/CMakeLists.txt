# The program as a user installs it and runs it from their own folders.
lavender_test(anywhere_test SOURCES anywhere_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock)

# cmake --install into a temporary prefix, then the installed program from an
# empty folder (tests/app/install_test.sh).
add_test(NAME install_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install_test PROPERTIES LABELS install TIMEOUT 600 ENVIRONMENT "EGL_LOG_LEVEL=fatal")

# `lavender run`: segmenters checked before any run, sweeps on shared workers, --resume.
lavender_test(run_cli_test SOURCES run_cli_test.cc DEPS lavender_testing)

# Sharded sweeps and lavender merge.
lavender_test(merge_cli_test SOURCES merge_cli_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock)
