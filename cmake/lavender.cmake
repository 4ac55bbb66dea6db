# Helpers that keep each module's CMakeLists.txt to a few lines.

# lavender_module(NAME SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# Builds the static library lavender_<NAME> with the public headers under
# include/lavender/<NAME>/.
function(lavender_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(lavender_${name} STATIC ${M_SOURCES})
  target_include_directories(lavender_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(lavender_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  target_compile_definitions(lavender_${name} PRIVATE
    LAVENDER_VERSION="${PROJECT_VERSION}")
endfunction()

# lavender_test(NAME SOURCES ... DEPS ...)
# A GoogleTest executable registered with CTest. Tests find the repository
# and the shared test data (which may be absent) through compile definitions.
function(lavender_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LAVENDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LAVENDER_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/../shared/testdata"
    LAVENDER_BINARY="$<TARGET_FILE:lavender>")
  # Every TEST_P names its cases (a name generator), so CTest takes GoogleTest's
  # names as they are: NO_PRETTY_VALUES keeps the printed parameter (a path
  # of this machine, a struct's bytes) out of the test's name.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES
    PROPERTIES ENVIRONMENT "EGL_LOG_LEVEL=fatal")
endfunction()

# lavender_benchmark(NAME SOURCES ... DEPS ...)
function(lavender_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_DEPS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE LAVENDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
