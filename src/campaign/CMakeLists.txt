# A campaign: a scenario's runs planned (every variant of its sweep times
# every run of its list, all checked before any starts), run in a batch of
# long-lived worker processes, split into shards and merged again. Apart
# from the loop (src/sim): a caller other than the program (a Python
# module, a test) runs a sweep with it.
lavender_module(campaign
  SOURCES plan.cc batch.cc worker.cc worker_process.cc channel.cc shard.cc campaign.cc
  DEPS lavender_sim lavender_sim_results lavender_io lavender_config lavender_common nlohmann_json::nlohmann_json
  PRIVATE_DEPS lavender_field lavender_mission lavender_physics lavender_perception)
