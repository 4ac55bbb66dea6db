# The Python package `lavender` (docs/python.md): the C++ core
# lavender._lavender (pybind11) and the pure-Python layer in python/lavender/,
# both put into <build>/python/lavender/ so that PYTHONPATH=<build>/python
# imports it, and installed where Debian's python3 finds packages under the
# prefix. Debian's interpreter, whatever python3 comes first on PATH.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG REQUIRED)

set(package_dir ${PROJECT_BINARY_DIR}/python/lavender)
pybind11_add_module(lavender_python module.cc env.cc)
set_target_properties(lavender_python PROPERTIES
  OUTPUT_NAME _lavender
  LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(lavender_python PRIVATE lavender_campaign lavender_sim lavender_nn lavender_bag lavender_video
                                              lavender_perception lavender_common)

# The pure-Python files, copied beside the module at build time.
file(GLOB package_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/lavender/*.py)
set(copied)
foreach(source IN LISTS package_sources)
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${package_dir}/${name}
    DEPENDS ${source})
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(lavender_python_sources ALL DEPENDS ${copied})
add_dependencies(lavender_python lavender_python_sources)

# <prefix>/lib/python3.X/dist-packages: Debian's python3 searches it for
# the prefix /usr/local.
set(LAVENDER_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages/lavender")
install(TARGETS lavender_python LIBRARY DESTINATION ${LAVENDER_PYTHON_INSTALL_DIR})
install(FILES ${package_sources} DESTINATION ${LAVENDER_PYTHON_INSTALL_DIR})
