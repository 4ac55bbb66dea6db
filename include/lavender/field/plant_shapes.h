// Nominal plant sizes per growth stage: the targets the mesh generator
// (tools/meshgen) builds the lavender models to, and the figures spec
// validation uses before any model is loaded. The sizes a field actually
// uses are the ones measured from the meshes (assets/plants/models.yaml).
#pragma once

#include <string>

namespace lavender::field {

enum class GrowthStage { kYoung, kMature, kBlooming };

struct StageShape {
  double height_m;           // top of the flower spikes above the ground
  double canopy_diameter_m;  // widest reach, flower stems included
  double foliage_diameter_m; // the grey-green dome under the stems
  double core_radius_m;      // woody base: touching it is a collision
};

// Young: a small cushion with green buds; mature: full dome, upright spikes;
// blooming: flower stems splay outward, so the canopy reaches into the corridor.
StageShape stage_shape(GrowthStage stage);

// "young" | "mature" | "blooming"; the parser assumes the name was validated.
GrowthStage parse_stage(const std::string& name);
const char* stage_name(GrowthStage stage);

}  // namespace lavender::field
