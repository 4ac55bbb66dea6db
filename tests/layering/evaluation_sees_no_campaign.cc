// Links lavender_evaluation: it reads what a campaign wrote, never the campaign.
#include "lavender/evaluation/compare.h"
#include "lavender/campaign/plan.h"
