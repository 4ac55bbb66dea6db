lavender_module(mission
  SOURCES route.cc headland.cc
  DEPS lavender_control lavender_field lavender_geometry lavender_config opencv_core Eigen3::Eigen
  PRIVATE_DEPS lavender_common)
