lavender_test(report_test SOURCES report_test.cc DEPS lavender_sim lavender_testing GTest::gmock)
lavender_test(regress_test SOURCES regress_test.cc DEPS lavender_sim lavender_testing GTest::gmock)
lavender_test(sweep_report_test SOURCES sweep_report_test.cc DEPS lavender_sim opencv_imgcodecs)
lavender_test(plots_test SOURCES plots_test.cc DEPS lavender_sim opencv_imgcodecs)
