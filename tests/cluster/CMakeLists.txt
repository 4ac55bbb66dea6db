# A one-node Slurm cluster on localhost (tests/cluster/slurm_test.sh): a 6-run
# sweep submitted with tools/slurm_submit.sh as 3 shards and a merge must
# equal the same sweep run unsharded. Needs root and Debian's slurmctld,
# slurmd, slurm-client and munge (tools/install_deps.sh); fails, not skips,
# without them. Alone (RUN_SERIAL): its jobs use both cores of a CI machine.
#   ctest -L cluster --output-on-failure
add_test(NAME Cluster.SlurmShardedSweepEqualsUnsharded
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:lavender> ${PROJECT_SOURCE_DIR})
set_tests_properties(Cluster.SlurmShardedSweepEqualsUnsharded PROPERTIES
  LABELS cluster TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT "EGL_LOG_LEVEL=fatal")
