lavender_module(config
  SOURCES document.cc rules.cc visit.cc
  DEPS lavender_common yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE_DEPS lavender_io)
