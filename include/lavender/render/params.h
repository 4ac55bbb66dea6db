// The renderer's quality settings: levels of detail, the shadow map and the
// far plane, the trade between cost and fidelity. Keys are the config keys
// under `render.`; they are validated when a scenario or `lavender render`
// reads them (config/visit.h), so that a bad value ends in exit status 2
// before anything renders.
// Threading: a plain value.
#pragma once

#include "lavender/config/visit.h"

namespace lavender::render {

// The near clipping plane is half the camera's depth_min_m, and at most this.
inline constexpr double kNearPlaneMaxM = 0.05;

struct RenderParams {
  // Distances are for the default 224-pixel D435 view and grow with the
  // pixels per radian of larger images. On llvmpipe every triangle drawn
  // costs about 0.13 us (set-up, binning, rasterising), nearly whatever its
  // size, so the levels change early: at 1 m a mature plant spans about
  // 100 px at 224, where the fine mesh (about 1,900 triangles) starts to
  // show; at 3 m about 35 px, which the coarse one (about 100) fills; past
  // 7 m under 15 px, for the renderer's own 15-triangle far level, and past
  // 14 m under 7 px, for a 9-triangle one (a row start sees a thousand
  // plants there: -0.9 ms of 4.2 for that frame). Side by
  // side at 224 x 224 these images and ones with 1 / 4 / 9 m look alike
  // (mid-row plants a little more faceted); the frame costs about 15 % less.
  // Terrain at 0.75 m (instead of 1.5) halves its triangles and saves 0.4 ms
  // of 3.9 at 224 x 224; the ruts in the corridor stay, a little more
  // faceted past a metre, under a pixel at 224.
  double lod_medium_m = 1.0;    // plants farther than this use the medium mesh
  double lod_coarse_m = 3.0;    // farther than this the coarse one
  double lod_far_m = 7.0;       // farther than this the far level
  double lod_distant_m = 14.0;  // and farther than this the distant one
  double terrain_lod_m = 0.75;  // terrain chunks halve their resolution at 1, 2, 4, 8 times this distance
  int shadow_map_px = 512;      // side of the square shadow map: 2 cm texels over 10 m
  double shadow_extent_m = 10.0;// side of the ground square ahead of the camera that receives shadows
  double far_m = 300.0;         // far clipping plane (sky beyond)

  template <class V>
  void visit(V& v) {
    v("lod_medium_m", lod_medium_m, config::positive());
    v("lod_coarse_m", lod_coarse_m, config::positive());
    v("lod_far_m", lod_far_m, config::positive());
    v("lod_distant_m", lod_distant_m, config::positive());
    v("terrain_lod_m", terrain_lod_m, config::positive());
    v("shadow_map_px", shadow_map_px, config::int_in_range(64, 8192));
    v("shadow_extent_m", shadow_extent_m, config::positive());
    v("far_m", far_m, config::positive());
  }
  // The level distances ascend (equal ones skip a level: lod_far_m =
  // lod_distant_m never draws the far level), and the far plane lies beyond
  // the near one.
  void validate(const config::Checker& c) const;
};

}  // namespace lavender::render
