lavender_test(perception_test SOURCES colour_segmenter_test.cc label_segmenters_test.cc DEPS lavender_perception GTest::gmock)
