lavender_test(config_test SOURCES config_test.cc DEPS lavender_config lavender_control GTest::gmock)
lavender_test(search_path_test SOURCES search_path_test.cc DEPS lavender_config GTest::gmock)
