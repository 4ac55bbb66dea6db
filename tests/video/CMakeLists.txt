# `lavender run --video`, read back with OpenCV.
lavender_test(video_test SOURCES video_test.cc
              DEPS lavender_video lavender_testing opencv_videoio nlohmann_json::nlohmann_json)
