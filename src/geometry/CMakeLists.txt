lavender_module(geometry SOURCES pose.cc polyline.cc dubins.cc DEPS Eigen3::Eigen)
