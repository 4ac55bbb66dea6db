lavender_module(common SOURCES rng.cc)
