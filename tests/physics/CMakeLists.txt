lavender_test(physics_test
  SOURCES urdf_model_test.cc skid_steer_test.cc canopy_grid_test.cc static_scene_test.cc world_test.cc
  DEPS lavender_physics)
