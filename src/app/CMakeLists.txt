add_executable(lavender main.cc args.cc output.cc cmd_replay.cc cmd_field.cc)
target_link_libraries(lavender PRIVATE lavender_control lavender_perception lavender_replay lavender_io lavender_field)
target_compile_definitions(lavender PRIVATE LAVENDER_VERSION="${PROJECT_VERSION}")
# The network's commands; lavender_nn brings libtorch.
target_sources(lavender PRIVATE cmd_train.cc cmd_eval_seg.cc cmd_dataset.cc)
target_link_libraries(lavender PRIVATE lavender_nn)
# lavender render: the camera (EGL).
target_sources(lavender PRIVATE cmd_render.cc)
target_link_libraries(lavender PRIVATE lavender_render)
# lavender run, merge, regress and compare: the closed loop, its results, shards, their
# regression and comparison, and the JUnit XML of each.
target_sources(lavender PRIVATE cmd_regress.cc cmd_compare.cc cmd_run.cc cmd_merge.cc check_outputs.cc)
target_link_libraries(lavender PRIVATE lavender_campaign lavender_sim lavender_evaluation)
# lavender report: a results folder's page again.
target_sources(lavender PRIVATE cmd_report.cc)
target_link_libraries(lavender PRIVATE lavender_html)
# Recorders (ROS bags, videos) and bag replay.
target_sources(lavender PRIVATE recorders.cc)
target_link_libraries(lavender PRIVATE lavender_bag lavender_video)
install(TARGETS lavender RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
