find_package(PkgConfig REQUIRED)
# epoxy resolves EGL and GL entry points at run time (libEGL is opened by it).
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

set(render_sources camera.cc lighting.cc noise.cc egl_context.cc renderer.cc)
set(render_deps lavender_config lavender_common lavender_geometry opencv_core Eigen3::Eigen)
# The parts that need the field and mesh libraries build once those exist.
if(TARGET lavender_field)
  list(APPEND render_sources on_terrain.cc)
  list(APPEND render_deps lavender_field)
endif()
if(TARGET lavender_mesh)
  list(APPEND render_sources model_meshes.cc)
  list(APPEND render_deps lavender_mesh)
endif()
lavender_module(render
  SOURCES ${render_sources}
  DEPS ${render_deps}
  PRIVATE_DEPS PkgConfig::EPOXY)
