lavender_test(control_test SOURCES histogram_test.cc DEPS lavender_control)
