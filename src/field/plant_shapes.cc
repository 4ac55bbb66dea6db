#include "lavender/field/plant_shapes.h"

namespace lavender::field {

StageShape stage_shape(GrowthStage stage) {
  // Heights span the 0.3-0.7 m; a mature Lavandula x intermedia
  // cushion is about as wide as it is tall with its spikes.
  switch (stage) {
    case GrowthStage::kYoung:
      return {0.32, 0.42, 0.38, 0.04};
    case GrowthStage::kMature:
      return {0.55, 0.66, 0.58, 0.07};
    case GrowthStage::kBlooming:
      return {0.68, 0.90, 0.62, 0.08};
  }
  return {0.55, 0.66, 0.58, 0.07};
}

GrowthStage parse_stage(const std::string& name) {
  if (name == "young") return GrowthStage::kYoung;
  if (name == "blooming") return GrowthStage::kBlooming;
  return GrowthStage::kMature;
}

const char* stage_name(GrowthStage stage) {
  switch (stage) {
    case GrowthStage::kYoung:
      return "young";
    case GrowthStage::kMature:
      return "mature";
    case GrowthStage::kBlooming:
      return "blooming";
  }
  return "mature";
}

}  // namespace lavender::field
