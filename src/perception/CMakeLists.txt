lavender_module(perception
  SOURCES colour_segmenter.cc label_segmenters.cc params.cc external_segmenter.cc
  DEPS lavender_config lavender_external opencv_core opencv_imgproc)
