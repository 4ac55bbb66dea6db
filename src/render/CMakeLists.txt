find_package(PkgConfig REQUIRED)
# epoxy resolves EGL and GL entry points at run time (libEGL is opened by it).
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

lavender_module(render
  SOURCES camera.cc on_terrain.cc lighting.cc noise.cc params.cc egl_context.cc field_meshes.cc renderer.cc
  DEPS lavender_field lavender_mesh lavender_perception lavender_config lavender_common lavender_geometry
       opencv_core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::EPOXY)
