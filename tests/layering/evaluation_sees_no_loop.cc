// Links lavender_evaluation: results are judged from their files, so the
// evaluation sees the results' headers and not the loop's.
#include "lavender/evaluation/regress.h"
#include "lavender/sim/report.h"
#include "lavender/sim/run.h"
