lavender_test(common_test SOURCES rng_test.cc error_test.cc text_test.cc DEPS lavender_common)
