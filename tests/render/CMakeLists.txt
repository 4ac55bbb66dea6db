lavender_test(render_test
  SOURCES camera_test.cc lighting_test.cc params_test.cc renderer_test.cc
  DEPS lavender_render)
lavender_test(render_cli_test
  SOURCES cli_test.cc
  DEPS lavender_testing lavender_io)
