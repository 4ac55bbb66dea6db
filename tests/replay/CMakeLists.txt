lavender_test(replay_test SOURCES replay_test.cc DEPS lavender_common lavender_testing opencv_imgcodecs nlohmann_json::nlohmann_json GTest::gmock)
