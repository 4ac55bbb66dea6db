
# The generated-field case runs once the field module is in the tree.
lavender_benchmark(physics_step_benchmark SOURCES physics_step_benchmark.cc
  DEPS lavender_physics $<TARGET_NAME_IF_EXISTS:lavender_field>)
target_compile_definitions(physics_step_benchmark PRIVATE
  $<$<TARGET_EXISTS:lavender_field>:LAVENDER_HAVE_FIELD_GENERATOR>)
lavender_benchmark(control_benchmark SOURCES control_benchmark.cc DEPS lavender_control lavender_common)
lavender_benchmark(nn_benchmark SOURCES nn_benchmark.cc DEPS lavender_nn)
lavender_benchmark(render_benchmark SOURCES render_benchmark.cc DEPS lavender_render lavender_field)
lavender_benchmark(field_benchmark SOURCES field_benchmark.cc DEPS lavender_field)
