lavender_module(control
  SOURCES histogram.cc controller.cc
  DEPS lavender_config opencv_core)
