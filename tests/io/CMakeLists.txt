lavender_test(plot_test SOURCES plot_test.cc DEPS lavender_io)
lavender_test(files_test SOURCES files_test.cc DEPS lavender_io)
lavender_test(images_test SOURCES images_test.cc DEPS lavender_io GTest::gmock opencv_imgcodecs)
