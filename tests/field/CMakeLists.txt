lavender_test(field_test
  SOURCES spec_test.cc generator_test.cc catalogue_test.cc field_io_test.cc cli_test.cc
  DEPS lavender_field lavender_io lavender_config lavender_common)
