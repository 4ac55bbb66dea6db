// Links lavender_control: its own header and its dependency config's are visible.
#include "lavender/config/visit.h"
#include "lavender/control/histogram.h"
