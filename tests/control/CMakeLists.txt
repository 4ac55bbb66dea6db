lavender_test(control_test SOURCES histogram_test.cc dwa_test.cc DEPS lavender_control)
# The robust follower on frames from the real renderer (EGL, llvmpipe).
lavender_test(robust_test SOURCES robust_test.cc DEPS lavender_control lavender_render)
# The robust follower in the closed loop through the program (oracle labels).
lavender_test(robust_loop_test SOURCES robust_loop_test.cc DEPS lavender_testing nlohmann_json::nlohmann_json)
