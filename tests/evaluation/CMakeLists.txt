# The statistics against hand-computed values; regress and compare on
# synthetic results folders (written by sim::write_batch_files), and
# through the real program; JUnit files of the real program against the
# schema (junit.xsd) with xmllint.
lavender_test(paired_stats_test SOURCES paired_stats_test.cc DEPS lavender_evaluation)
lavender_test(regress_test SOURCES regress_test.cc regress_cases_test.cc DEPS lavender_evaluation lavender_sim_results lavender_io lavender_testing nlohmann_json::nlohmann_json GTest::gmock)
lavender_test(compare_test SOURCES compare_test.cc DEPS lavender_evaluation lavender_sim_results lavender_io lavender_testing nlohmann_json::nlohmann_json opencv_imgcodecs GTest::gmock)
lavender_test(junit_test SOURCES junit_test.cc DEPS lavender_evaluation lavender_sim_results lavender_io lavender_testing GTest::gmock)
target_compile_definitions(junit_test PRIVATE LAVENDER_JUNIT_XSD="${CMAKE_CURRENT_SOURCE_DIR}/junit.xsd")
