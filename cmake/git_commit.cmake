# Script mode (cmake -P): writes OUTPUT, a header defining LAVENDER_GIT_COMMIT,
# the commit SOURCE_DIR is checked out at ("-dirty" when tracked files are
# changed, "unknown" outside a git checkout). The file is rewritten only when
# that changes, so a build recompiles its one user only after a commit.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse HEAD
  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE status)
if(NOT status EQUAL 0 OR NOT commit)
  set(commit unknown)
else()
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no
    OUTPUT_VARIABLE changes ERROR_QUIET)
  if(changes)
    string(APPEND commit "-dirty")
  endif()
endif()
file(CONFIGURE OUTPUT "${OUTPUT}" CONTENT "#pragma once\n#define LAVENDER_GIT_COMMIT \"${commit}\"\n")
