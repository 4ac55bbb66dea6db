# Bullet through CMake's own FindBullet (absolute paths; the package's
# BulletConfig.cmake has relative ones). Its headers are SYSTEM: they warn.
find_package(Bullet REQUIRED)
find_package(urdfdom REQUIRED)
# TinyXML, urdfdom's own XML parser: the joints are checked with it first.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

lavender_module(physics
  SOURCES urdf_model.cc urdf_joint_graph.cc skid_steer.cc canopy_grid.cc static_scene.cc world.cc
  DEPS lavender_field lavender_config lavender_geometry Eigen3::Eigen
  PRIVATE_DEPS lavender_io urdfdom::urdfdom_model PkgConfig::TINYXML ${BULLET_LIBRARIES})
target_include_directories(lavender_physics SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
