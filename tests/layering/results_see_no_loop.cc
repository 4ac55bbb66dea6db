// Links lavender_sim_results only: results (tables, plots, regression) link
// neither GL nor Bullet, so the loop's headers must not compile here.
#include "lavender/sim/report.h"
#include "lavender/sim/run.h"
