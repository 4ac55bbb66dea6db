lavender_test(geometry_test SOURCES pose_test.cc polyline_test.cc dubins_test.cc DEPS lavender_geometry)
