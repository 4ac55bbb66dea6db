# The segmentation network. Its own library so that torch's compile cost and
# link weight stay out of every module that does not need it.
find_package(Torch REQUIRED)
find_package(ZLIB REQUIRED)  # the model file's CRC-32s (archive_check.cc)
lavender_module(nn
  SOURCES model.cc archive_check.cc train.cc dataset.cc augment.cc eval.cc nn_segmenter.cc torchscript_segmenter.cc segmenters.cc
  DEPS lavender_perception lavender_config lavender_io lavender_common opencv_core opencv_imgproc
  PRIVATE_DEPS ${TORCH_LIBRARIES} ZLIB::ZLIB)
