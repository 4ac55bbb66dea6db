# Self-contained HTML pages (page.h) and the report of a results folder
# (results_report.h), read from the folder's files: no results code, so that
# results code (sim_results: the plan's reports, regression) and the
# commands above it can all make pages.
lavender_module(html
  SOURCES text.cc page.cc results_report.cc
  DEPS lavender_common opencv_core
  PRIVATE_DEPS lavender_io nlohmann_json::nlohmann_json opencv_imgcodecs)
