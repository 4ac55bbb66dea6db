lavender_test(mesh_test SOURCES mesh_test.cc DEPS lavender_mesh lavender_field lavender_common GTest::gmock)
