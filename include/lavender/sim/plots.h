// Trajectory pictures, like the paper's Figure 3 (plant rows, the ideal
// centerline, the robot's path), drawn with io::Plot. BGR CV_8UC3, for
// io::write_bgr.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "lavender/field/field.h"
#include "lavender/sim/result.h"

namespace lavender::sim {

// One run, two panels. Top: the field seen from above around r.corridor, x
// along the row: the two bounding rows (row lines green dashed, plants as
// green dots, canopies faint green), the centerline (blue), the path
// (gold), start and end, brushes (orange) and collisions (red, with the
// plant's core ringed when the event names it); y is exaggerated by a
// stated factor so that centimetres of lateral error show. Bottom: lateral
// error [m] against distance along the row [m], with the run's RMSE.
// Collision events are placed at data "position" [x, y] if given, else at
// the robot's position at the event's time; data "instance" (a plant index)
// rings that plant.
cv::Mat plot_run(const field::Field& field, const RunResult& r);

// All runs' lateral error against distance along the row in one plot, one
// colour per run with a legend (test number, seed, RMSE, outcome), and the
// batch's success rate and RMSE mean +/- std in the title.
cv::Mat plot_scenario(const std::vector<RunResult>& runs);

}  // namespace lavender::sim
