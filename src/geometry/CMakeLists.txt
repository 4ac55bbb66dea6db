lavender_module(geometry SOURCES pose.cc polyline.cc DEPS Eigen3::Eigen)
