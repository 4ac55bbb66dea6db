lavender_test(render_test
  SOURCES camera_test.cc lighting_test.cc renderer_test.cc
  DEPS lavender_render)
