lavender_test(mesh_test SOURCES mesh_test.cc textured_test.cc simplify_test.cc
  DEPS lavender_mesh lavender_field lavender_common opencv_imgcodecs nlohmann_json::nlohmann_json GTest::gmock)
