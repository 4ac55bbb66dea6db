lavender_test(control_test SOURCES histogram_test.cc dwa_test.cc DEPS lavender_control)
# The robust follower on frames from the real renderer (EGL, llvmpipe).
lavender_test(robust_test SOURCES robust_test.cc DEPS lavender_control lavender_render)
