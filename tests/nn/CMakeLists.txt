lavender_test(nn_test
  SOURCES model_test.cc train_test.cc dataset_test.cc augment_test.cc eval_test.cc
  DEPS lavender_nn lavender_io nlohmann_json::nlohmann_json)
# The only tests that include torch (slow to compile): batch-norm folding and
# the inference path against the plain forward.
find_package(Torch REQUIRED)
lavender_test(nn_net_test SOURCES net_test.cc inference_test.cc DEPS lavender_nn ${TORCH_LIBRARIES})
# Through the program: lavender dataset (needs EGL), train and eval-seg.
lavender_test(nn_cli_test SOURCES cli_test.cc DEPS lavender_nn lavender_io lavender_testing)
lavender_test(nn_shipped_model_test SOURCES shipped_model_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json)
