find_package(PkgConfig REQUIRED)
# epoxy resolves EGL and GL entry points at run time (libEGL is opened by it).
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

lavender_module(render
  SOURCES camera.cc lighting.cc noise.cc egl_context.cc renderer.cc on_terrain.cc model_meshes.cc
  # Frames carry perception's labels; the scene comes from field and mesh.
  DEPS lavender_field lavender_mesh lavender_perception lavender_config lavender_common lavender_geometry
       opencv_core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::EPOXY)
