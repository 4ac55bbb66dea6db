lavender_module(io
  SOURCES files.cc images.cc output_folder.cc plot.cc
  DEPS lavender_common opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE_DEPS OpenSSL::Crypto)
