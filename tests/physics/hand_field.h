// Fields built by hand for the physics tests and benchmark, until they can
// come from the field generator: a terrain grid, and optionally rows of plants.
#pragma once

#include <cmath>

#include "lavender/field/field.h"

namespace lavender::physics::testing {

// A heightfield covering [x0, x0 + size_x] x [y0, y0 + size_y]; `bump_m` adds
// gentle undulation (0: flat).
inline field::Terrain hand_terrain(double x0, double y0, double size_x, double size_y, double cell_m,
                                   double bump_m = 0) {
  field::Terrain t;
  t.origin_x_m = x0;
  t.origin_y_m = y0;
  t.cell_m = cell_m;
  t.nx = static_cast<int>(std::round(size_x / cell_m)) + 1;
  t.ny = static_cast<int>(std::round(size_y / cell_m)) + 1;
  t.height_m.resize(static_cast<std::size_t>(t.nx) * t.ny);
  t.colour.assign(t.height_m.size(), Eigen::Vector3f(0.4f, 0.3f, 0.2f));
  for (int iy = 0; iy < t.ny; ++iy) {
    for (int ix = 0; ix < t.nx; ++ix) {
      const double x = x0 + ix * cell_m, y = y0 + iy * cell_m;
      t.height_m[static_cast<std::size_t>(iy) * t.nx + ix] =
          static_cast<float>(bump_m * std::sin(0.7 * x) * std::cos(0.9 * y));
    }
  }
  return t;
}

inline field::Instance hand_plant(double x, double y, int row = 0) {
  field::Instance p;
  p.position = Eigen::Vector3d(x, y, 0);
  p.height_m = 0.6;
  p.canopy_radius_m = 0.35;
  p.core_radius_m = 0.08;
  p.row = row;
  return p;
}

// `rows` rows along +x of `length_m`, `pitch_m` apart, a plant every
// `spacing_m`, with 5 m headlands.
inline field::Field hand_rows(int rows, double length_m, double pitch_m, double spacing_m, double bump_m) {
  field::Field f;
  f.name = "hand_rows";
  f.row_pitch_m = pitch_m;
  f.row_length_m = length_m;
  f.headland_m = 5;
  f.terrain = hand_terrain(-5, -5, length_m + 10, (rows - 1) * pitch_m + 10, 0.1, bump_m);
  for (int r = 0; r < rows; ++r) {
    for (double x = 0; x <= length_m + 1e-9; x += spacing_m) f.plants.push_back(hand_plant(x, r * pitch_m, r));
  }
  return f;
}

}  // namespace lavender::physics::testing
