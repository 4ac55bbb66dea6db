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

# One rule for output folders: refused when they hold something, --replace, locks, path lengths.
lavender_test(output_folder_cli_test SOURCES output_folder_cli_test.cc DEPS lavender_testing GTest::gmock)

# Features together: {one row, coverage} x {plain, bag, video, both} x {paper, robust} x {oracle, nn}, with shards and --resume.
lavender_test(feature_matrix_test SOURCES feature_matrix_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock)

# Bad values refused before any work, absent numbers as absent, messages that blame what was changed.
lavender_test(input_checks_cli_test SOURCES input_checks_cli_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock)

# Results name their inputs; --resume and merge act on what changed.
lavender_test(provenance_cli_test SOURCES provenance_cli_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock)

# Figures the docs quote from committed results match those results.
lavender_test(docs_figures_test SOURCES docs_figures_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock)

# Plant damage, and the supervisor's interventions: counted, placed, reported.
lavender_test(damage_supervisor_cli_test SOURCES damage_supervisor_cli_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock)

# A world of plant and weed models from files (glTF written here, cropcraft's OBJ) through run, field, render, dataset.
lavender_test(catalogue_cli_test SOURCES catalogue_cli_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock opencv_imgcodecs opencv_core)
