add_library(lavender_testing STATIC cli.cc)
target_include_directories(lavender_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(lavender_testing PRIVATE LAVENDER_BINARY="$<TARGET_FILE:lavender>")
add_dependencies(lavender_testing lavender)
