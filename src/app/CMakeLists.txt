add_executable(lavender main.cc args.cc cmd_replay.cc)
target_link_libraries(lavender PRIVATE lavender_control)
target_compile_definitions(lavender PRIVATE LAVENDER_VERSION="${PROJECT_VERSION}")
