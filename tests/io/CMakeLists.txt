lavender_test(plot_test SOURCES plot_test.cc DEPS lavender_io)
