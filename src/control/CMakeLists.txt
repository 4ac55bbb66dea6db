lavender_module(control
  SOURCES histogram.cc controller.cc robust.cc row_follower.cc dwa.cc
  DEPS lavender_geometry lavender_config opencv_core Eigen3::Eigen)
