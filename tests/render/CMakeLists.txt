# The CPU parts of the renderer (src/render/ private headers included):
# no EGL context is made.
lavender_test(render_cpu_test
  SOURCES camera_test.cc lighting_test.cc params_test.cc far_mesh_test.cc scene_tables_test.cc
          terrain_chunks_test.cc culling_test.cc light_terms_test.cc projection_test.cc
          readback_test.cc
  DEPS lavender_render)
# The D435 depth model on synthetic depth images, and its keys' rules.
lavender_test(depth_model_test
  SOURCES depth_model_test.cc
  DEPS lavender_render)
# The renderer on a real EGL context (llvmpipe without a GPU).
lavender_test(render_test
  SOURCES renderer_test.cc d435_render_test.cc shipped_frames_test.cc textured_render_test.cc
  DEPS lavender_render)
lavender_test(render_cli_test
  SOURCES cli_test.cc
  DEPS lavender_testing lavender_io)
