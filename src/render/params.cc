// RenderParams' rules that tie fields together (params.h).
// Threading: pure.
#include "lavender/render/params.h"

namespace lavender::render {

void RenderParams::validate(const config::Checker& c) const {
  // Each level's start against the one before it, in order.
  const struct {
    const char* key;
    double value;
  } levels[] = {{"lod_medium_m", lod_medium_m}, {"lod_coarse_m", lod_coarse_m}, {"lod_far_m", lod_far_m},
                {"lod_distant_m", lod_distant_m}};
  for (std::size_t i = 1; i < std::size(levels); ++i) {
    if (levels[i].value < levels[i - 1].value) {
      c.fail(levels[i].key,
             std::string("must be >= ") + levels[i - 1].key + " (" + config::describe(levels[i - 1].value) + ")",
             levels[i].value);
    }
  }
  if (far_m <= kNearPlaneMaxM) {
    c.fail("far_m", "must be > " + config::describe(kNearPlaneMaxM) + " (the near clipping plane's farthest)", far_m);
  }
}

}  // namespace lavender::render
