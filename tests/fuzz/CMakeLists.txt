# libFuzzer targets for the loaders (built only with -DLAVENDER_FUZZ=ON, see
# README.md). Each links the library whose entry point it feeds; CTest runs
# each (label `fuzz`) on a copy of its seed corpus: every seed, then a fixed
# number of executions from a fixed seed, the same on every CI run (about
# 10 s each here); open-ended exploration is tools/fuzz.sh's.
add_library(lavender_fuzz_input STATIC fuzz_input.cc)
target_link_libraries(lavender_fuzz_input PUBLIC lavender_common)

function(lavender_fuzz name)
  cmake_parse_arguments(F "" "RUNS" "DEPS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_link_libraries(${name}_fuzz PRIVATE lavender_fuzz_input ${F_DEPS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name}_fuzz PRIVATE LAVENDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${name}_fuzz>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_BINARY_DIR}/work/${name}
                   runs=${F_RUNS})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

# Everything that includes torch's headers needs torch_with_clang.h (see there).
set(torch_with_clang -D_GLIBCXX20_CONSTEXPR= -include ${CMAKE_CURRENT_SOURCE_DIR}/torch_with_clang.h)
target_compile_options(lavender_nn PRIVATE ${torch_with_clang})

# The model target's seeds (see make_model_seeds.cc); not part of `all`.
find_package(Torch REQUIRED)
add_executable(make_model_seeds EXCLUDE_FROM_ALL make_model_seeds.cc)
target_link_libraries(make_model_seeds PRIVATE ${TORCH_LIBRARIES})
target_compile_options(make_model_seeds PRIVATE ${torch_with_clang})

# RUNS: CTest's executions after the seeds, about 10 s at each target's rate
# on the shared 2-core machine (tools/fuzz.sh prints the rate).
lavender_fuzz(world RUNS 40000 DEPS lavender_field)
lavender_fuzz(scenario RUNS 5000 DEPS lavender_campaign)
lavender_fuzz(urdf RUNS 40000 DEPS lavender_physics)
lavender_fuzz(mesh RUNS 5000 DEPS lavender_mesh)
# The readers of the files a model names: private headers of src/mesh.
lavender_fuzz(mtl_refs RUNS 200000 DEPS lavender_mesh)
lavender_fuzz(gltf_refs RUNS 140000 DEPS lavender_mesh)
target_include_directories(mtl_refs_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/src/mesh)
target_include_directories(gltf_refs_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/src/mesh)
lavender_fuzz(replay RUNS 35000 DEPS lavender_replay)
lavender_fuzz(model RUNS 1800 DEPS lavender_nn)
lavender_fuzz(regress RUNS 30000 DEPS lavender_evaluation)
lavender_fuzz(shard RUNS 45000 DEPS lavender_campaign)
lavender_fuzz(external RUNS 200000 DEPS lavender_external)
