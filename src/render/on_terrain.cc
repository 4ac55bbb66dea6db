// Kept apart from camera.cc: it is the only part of the camera model that
// needs the field library (Terrain::height_at). Threading: pure.
#include <algorithm>
#include <cmath>

#include "lavender/field/field.h"
#include "lavender/render/camera.h"

namespace lavender::render {

Eigen::Isometry3d base_pose_on_terrain(const field::Terrain& terrain, const geometry::Pose2& pose) {
  // The slope over about the Husky's half length, so the sampling neither
  // follows single grid cells nor flattens real slopes.
  const double h = std::max(terrain.cell_m, 0.25);
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  auto height = [&](double along, double across) {
    return terrain.height_at(pose.x + c * along - s * across, pose.y + s * along + c * across);
  };
  const double z = height(0, 0);
  const double slope_forward = (height(h, 0) - height(-h, 0)) / (2 * h);
  const double slope_left = (height(0, h) - height(0, -h)) / (2 * h);
  // REP-103: a positive pitch puts the nose down, a positive roll the left
  // side up; so the nose rises with the ground ahead, the left side with the
  // ground to the left.
  const double pitch = -std::atan(slope_forward);
  const double roll = std::atan(slope_left);
  return base_pose(pose.x, pose.y, z, roll, pitch, pose.yaw);
}

}  // namespace lavender::render
