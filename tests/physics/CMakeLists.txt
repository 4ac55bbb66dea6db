lavender_test(physics_test
  SOURCES urdf_model_test.cc skid_steer_test.cc world_test.cc
  DEPS lavender_physics)
