# Results judged against results: regression against a baseline, paired
# comparison of a candidate with a base (McNemar, bootstrap), and the JUnit
# XML that CI systems read. Reads results from disk (sim_results' formats);
# links neither the loop nor the campaign.
lavender_module(evaluation
  SOURCES results.cc paired_stats.cc regress.cc compare.cc junit.cc pages.cc
  DEPS lavender_sim_results lavender_io lavender_common nlohmann_json::nlohmann_json opencv_core
  PRIVATE_DEPS lavender_html)
