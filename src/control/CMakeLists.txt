lavender_module(control
  SOURCES params.cc histogram.cc controller.cc robust.cc row_follower.cc dwa.cc
  DEPS lavender_geometry lavender_config lavender_external opencv_core Eigen3::Eigen)
