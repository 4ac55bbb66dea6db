lavender_module(replay
  SOURCES recording.cc overlay.cc
  DEPS lavender_control lavender_perception lavender_io opencv_imgproc)
