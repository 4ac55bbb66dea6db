lavender_test(config_test SOURCES config_test.cc DEPS lavender_config lavender_control GTest::gmock)
