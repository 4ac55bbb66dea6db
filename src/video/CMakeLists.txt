# Run videos through OpenCV's videoio (FFmpeg backend).
lavender_module(video
  SOURCES recorder.cc
  DEPS lavender_sim
  PRIVATE_DEPS lavender_replay lavender_field opencv_imgproc opencv_videoio)
