// Links lavender_control only: physics is not among its dependencies, so this
// include must not compile.
#include "lavender/control/histogram.h"
#include "lavender/physics/world.h"
