lavender_module(field
  SOURCES plant_shapes.cc spec.cc catalogue.cc row_frame.cc terrain.cc generator.cc summary.cc field_io.cc top_view.cc
  DEPS lavender_config lavender_geometry lavender_mesh lavender_common Eigen3::Eigen opencv_core nlohmann_json::nlohmann_json
  PRIVATE_DEPS lavender_io opencv_imgproc)
