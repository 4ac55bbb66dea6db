// A top-view picture of a field for people: soil and beds, plant canopies and
// woody cores, weeds, row lines, corridor centerlines with their free widths,
// a legend and a scale bar. +x (along the rows) points right, +y up.
#pragma once

#include <opencv2/core.hpp>

#include "lavender/field/field.h"

namespace lavender::field {

struct TopViewOptions {
  int max_side_px = 2400;   // the longer side is scaled to fit
  double px_per_m = 60;     // preferred resolution, lowered to fit max_side_px
};

// A CV_8UC3 image in OpenCV's BGR order (write it with io::write_bgr).
cv::Mat draw_top_view(const Field& field, const TopViewOptions& options = {});

}  // namespace lavender::field
