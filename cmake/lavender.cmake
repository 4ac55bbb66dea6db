# Helpers that keep each module's CMakeLists.txt to a few lines.

# The build enforces the layering: a library's public include folder is a
# view under the build folder that holds its own headers alone, so a file
# sees exactly the headers of the libraries it links (its own, its DEPS and
# theirs, as CMake propagates them). An #include of any other module's header
# fails to compile: "lavender/<module>/<file>.h: No such file or directory".
#
# lavender_header_view(TARGET FOLDER [HEADERS h...])
# Gives TARGET the headers include/lavender/FOLDER/ (all of them, or the
# listed ones) as #include "lavender/FOLDER/...".
function(lavender_header_view target folder)
  cmake_parse_arguments(V "" "" "HEADERS" ${ARGN})
  set(view ${PROJECT_BINARY_DIR}/include_view/${target})
  file(REMOVE_RECURSE ${view})  # links only: symbolic links are removed, not followed
  file(MAKE_DIRECTORY ${view}/lavender)
  set(source ${PROJECT_SOURCE_DIR}/include/lavender/${folder})
  if(V_HEADERS)
    file(MAKE_DIRECTORY ${view}/lavender/${folder})
    foreach(header IN LISTS V_HEADERS)
      file(CREATE_LINK ${source}/${header} ${view}/lavender/${folder}/${header} SYMBOLIC)
    endforeach()
  else()
    file(CREATE_LINK ${source} ${view}/lavender/${folder} SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC ${view})
endfunction()

# lavender_module(NAME SOURCES ... [DEPS ...] [PRIVATE_DEPS ...] [FOLDER F HEADERS h...])
# Builds the static library lavender_<NAME> with the public headers under
# include/lavender/<NAME>/ (or the listed HEADERS of include/lavender/F/, for
# a library that is one part of a folder). DEPS are the libraries its public
# headers need; PRIVATE_DEPS those only its sources use.
function(lavender_module name)
  cmake_parse_arguments(M "" "FOLDER" "SOURCES;DEPS;PRIVATE_DEPS;HEADERS" ${ARGN})
  if(NOT M_FOLDER)
    set(M_FOLDER ${name})
  endif()
  add_library(lavender_${name} STATIC ${M_SOURCES})
  lavender_header_view(lavender_${name} ${M_FOLDER} HEADERS ${M_HEADERS})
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
