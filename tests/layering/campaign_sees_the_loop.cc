// Links lavender_campaign: the loop's headers and the results' are visible.
#include "lavender/campaign/campaign.h"
#include "lavender/sim/open_run.h"
#include "lavender/sim/report.h"
