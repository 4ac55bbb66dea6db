# Escaping and base64 (RFC 4648's vectors).
lavender_test(html_text_test SOURCES text_test.cc DEPS lavender_html)
# Pages: self-contained, escaped, marked tables, pictures that decode back, Markdown tables.
lavender_test(html_page_test SOURCES page_test.cc DEPS lavender_html GTest::gmock opencv_imgcodecs)
# report.html of results folders made by hand: batches, sweeps, runs, refusals.
lavender_test(results_report_test SOURCES results_report_test.cc
              DEPS lavender_html nlohmann_json::nlohmann_json GTest::gmock opencv_imgcodecs)
# Through the real program, and loaded in headless Chromium (skipped, saying
# why, when chromium-headless-shell is not installed).
lavender_test(report_cli_test SOURCES report_cli_test.cc
              DEPS lavender_testing nlohmann_json::nlohmann_json GTest::gmock opencv_imgcodecs)
