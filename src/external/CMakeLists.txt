# External processes in the loop (docs/external.md): their settings, the
# wire protocol and the child process behind its socket. No knowledge of
# runs: the sim's external driver and perception's external segmenter
# speak through it.
lavender_module(external
  SOURCES params.cc wire.cc peer.cc
  DEPS lavender_config lavender_common
  PRIVATE_DEPS)
