lavender_module(sim
  SOURCES
    result.cc
    report.cc
    plots.cc
    regress.cc
    sweep_report.cc
    metrics.cc
    scenario.cc
    world.cc
    monitors.cc
    latency_queue.cc
    run.cc
    plan.cc
    batch.cc
  DEPS lavender_field lavender_render lavender_physics lavender_control lavender_perception lavender_io lavender_geometry lavender_common nlohmann_json::nlohmann_json Eigen3::Eigen opencv_core opencv_imgproc)
