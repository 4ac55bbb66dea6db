// Terrain generation (internal to the generator): raised beds under the rows,
// roughness, soil colour and grass patches, all from named Rng streams.
#pragma once

#include <Eigen/Geometry>

#include "lavender/common/rng.h"
#include "lavender/field/field.h"
#include "lavender/field/spec.h"
#include "row_frame.h"

namespace lavender::field::detail {

// The grid's geometry over `box` (origin, cell, sample counts), no samples.
Terrain terrain_grid(const TerrainSpec& ts, const Eigen::AlignedBox2d& box);

Terrain make_terrain(const WorldSpec& spec, const RowFrame& frame, const Eigen::AlignedBox2d& box, const Rng& rng);

}  // namespace lavender::field::detail
