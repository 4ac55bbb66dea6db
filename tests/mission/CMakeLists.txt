lavender_test(mission_test SOURCES route_test.cc headland_test.cc DEPS lavender_mission lavender_field lavender_common GTest::gmock)
