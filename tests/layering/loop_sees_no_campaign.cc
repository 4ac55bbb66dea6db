// Links lavender_sim (the loop) only: the campaign (plans of whole
// scenarios, batches, workers, shards) builds on the loop, never the other
// way, so this include must not compile.
#include "lavender/sim/open_run.h"
#include "lavender/campaign/plan.h"
