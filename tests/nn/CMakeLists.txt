lavender_test(nn_test
  SOURCES model_test.cc train_test.cc dataset_test.cc augment_test.cc eval_test.cc
  DEPS lavender_nn lavender_io nlohmann_json::nlohmann_json)
# Tests that include torch (slow to compile): batch-norm folding and the
# inference path against the plain forward.
find_package(Torch REQUIRED)
lavender_test(nn_net_test SOURCES net_test.cc inference_test.cc DEPS lavender_nn ${TORCH_LIBRARIES})
# The torchscript segmenter, on models made in C++ (torch::jit::Module::define),
# alone and through the program.
lavender_test(nn_torchscript_test SOURCES torchscript_test.cc torchscript_cli_test.cc
  DEPS lavender_nn lavender_perception lavender_io lavender_testing ${TORCH_LIBRARIES})
# Through the program: lavender dataset (needs EGL), train and eval-seg.
lavender_test(nn_cli_test SOURCES cli_test.cc DEPS lavender_nn lavender_io lavender_testing)
lavender_test(nn_shipped_model_test SOURCES shipped_model_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json)
# examples/torchscript/export.py (Debian's python3-torch) and its model in a
# run; skipped where python3-torch is not installed.
add_test(NAME nn_torchscript_example
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/torchscript_example_test.sh $<TARGET_FILE:lavender> ${PROJECT_SOURCE_DIR})
set_tests_properties(nn_torchscript_example PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 ENVIRONMENT "EGL_LOG_LEVEL=fatal")
