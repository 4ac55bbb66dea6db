find_package(PkgConfig REQUIRED)
# epoxy resolves EGL and GL entry points at run time (libEGL is opened by it).
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

lavender_module(render
  SOURCES
    # the camera, lighting and quality settings, sensor noise and the D435 depth model
    camera.cc on_terrain.cc lighting.cc params.cc noise.cc depth_model.cc
    # the CPU parts of a frame: no GL
    far_mesh.cc terrain_chunks.cc scene_tables.cc culling.cc projection.cc readback.cc
    # GL: the three lifetimes and the frame's passes
    egl_context.cc gl.cc context.cc scene.cc view.cc renderer.cc
  DEPS lavender_field lavender_mesh lavender_perception lavender_config lavender_common lavender_geometry
       opencv_core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::EPOXY)
# The D435 model's per-pixel loops are written without branches; without
# trapping math the compiler may divide whatever the operand, and so
# vectorises them. No result changes (nothing here relies on FP traps).
set_source_files_properties(depth_model.cc PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
