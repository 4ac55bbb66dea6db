lavender_module(config
  SOURCES document.cc rules.cc visit.cc search_path.cc
  DEPS lavender_common yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE_DEPS lavender_io)
# The search path's two fixed places: the tree this program was built from
# (used only by a program inside this build folder) and the installed share
# folder, relative to <prefix>/bin.
set_source_files_properties(search_path.cc PROPERTIES COMPILE_DEFINITIONS
  "LAVENDER_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";LAVENDER_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";LAVENDER_INSTALL_DATADIR=\"${LAVENDER_INSTALL_DATADIR}\"")
