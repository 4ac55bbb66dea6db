// Links lavender_html only: pages are made from files (results_report.h)
// and from what callers give them, so that results code can make pages;
// the results' own headers must not compile here.
#include "lavender/html/page.h"
#include "lavender/sim/result.h"
