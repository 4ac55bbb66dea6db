lavender_module(sim
  SOURCES
    result.cc
    report.cc
    plots.cc
    regress.cc
    sweep_report.cc
  DEPS lavender_io lavender_geometry lavender_common nlohmann_json::nlohmann_json Eigen3::Eigen opencv_core opencv_imgproc)
