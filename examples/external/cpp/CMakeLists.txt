# The C++ external controller example (examples/external/README.md), built
# standalone against an installed lavender:
#
#   cmake -S examples/external/cpp -B build-controller -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-controller
#
# or as part of the simulator's build (add_subdirectory from its root), where
# the header comes from the source tree. Either way one target,
# lavender_example_controller. LAVENDER_INCLUDE_DIR names the folder holding
# lavender/external/client.h when it is elsewhere.
cmake_minimum_required(VERSION 3.16...3.28)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(lavender_example_controller LANGUAGES CXX)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  find_path(LAVENDER_INCLUDE_DIR lavender/external/client.h
            DOC "the folder holding lavender/external/client.h (<prefix>/include of an installed lavender)")
  if(NOT LAVENDER_INCLUDE_DIR)
    message(FATAL_ERROR "lavender/external/client.h not found: give -DCMAKE_PREFIX_PATH=<lavender's prefix> "
                        "or -DLAVENDER_INCLUDE_DIR=<folder holding lavender/external/client.h>")
  endif()
elseif(NOT LAVENDER_INCLUDE_DIR)
  # Inside the simulator's build: the header of this source tree.
  get_filename_component(LAVENDER_INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../../include" ABSOLUTE)
endif()

add_executable(lavender_example_controller controller.cc)
target_include_directories(lavender_example_controller PRIVATE "${LAVENDER_INCLUDE_DIR}")
target_compile_features(lavender_example_controller PRIVATE cxx_std_17)
