lavender_module(perception
  SOURCES colour_segmenter.cc label_segmenters.cc
  DEPS lavender_config opencv_core opencv_imgproc)
