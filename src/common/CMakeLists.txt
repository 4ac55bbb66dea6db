lavender_module(common SOURCES rng.cc text.cc)
