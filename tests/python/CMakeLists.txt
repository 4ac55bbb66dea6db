# The Python package's tests (pytest, Debian's interpreter), one CTest test
# per pytest test so that they run in parallel and fail by name.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(python_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "LAVENDER_BINARY=$<TARGET_FILE:lavender>"
  "LAVENDER_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  # The C++ external controller example, where the build has it (else test_external.py compiles it).
  "LAVENDER_EXAMPLE_CONTROLLER=$<$<TARGET_EXISTS:lavender_example_controller>:$<TARGET_FILE:lavender_example_controller>>"
  "EGL_LOG_LEVEL=fatal"
  "PYTHONDONTWRITEBYTECODE=1")
# The tests by name, as pytest would collect them (test_<name> functions;
# parametrised ones by their ids).
foreach(test_file IN ITEMS test_env.py test_external.py test_catalogue.py)
  file(STRINGS ${test_file} test_lines REGEX "^def test_")
  foreach(line IN LISTS test_lines)
    string(REGEX REPLACE "^def (test_[a-z0-9_]+).*" "\\1" test "${line}")
    add_test(NAME Python.${test}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}/${test_file}" -k "${test}")
    set_tests_properties(Python.${test} PROPERTIES LABELS python ENVIRONMENT "${python_env}" TIMEOUT 900)
  endforeach()
endforeach()
