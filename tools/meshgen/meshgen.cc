// lavender-meshgen: writes the project's plant and weed meshes (binary PLY
// with vertex colours, three levels of detail each) and the manifest
// assets/plants/models.yaml that the field generator reads.
//
//   lavender-meshgen --out assets/plants
//
// Deterministic: every shape is drawn from a lavender::Rng stream named after
// the model, so rerunning gives byte-identical files.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "lavender/common/rng.h"
#include "lavender/field/plant_shapes.h"
#include "lavender/io/files.h"
#include "lavender/mesh/ply.h"

namespace {

using lavender::Rng;
using lavender::mesh::Mesh;
using V3 = Eigen::Vector3f;

constexpr int kMaxTriangles[3] = {2000, 500, 120};

// Colours (as stored in the file, 0..1).
const V3 kWood(0.36f, 0.26f, 0.17f);
const V3 kFoliage(0.50f, 0.57f, 0.47f);  // grey-green lavender leaves
const V3 kStem(0.45f, 0.55f, 0.36f);
const V3 kGrassBase(0.28f, 0.45f, 0.17f), kGrassTip(0.62f, 0.66f, 0.36f);
const V3 kLeaf(0.22f, 0.46f, 0.15f);

class Builder {
 public:
  std::uint32_t vertex(const V3& p, const V3& c) {
    mesh.positions.push_back(p);
    mesh.colours.push_back(c.cwiseMax(0.0f).cwiseMin(1.0f));
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
  }
  void tri(std::uint32_t a, std::uint32_t b, std::uint32_t c) { mesh.indices.insert(mesh.indices.end(), {a, b, c}); }
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) { tri(a, b, c), tri(a, c, d); }

  // Two unit vectors perpendicular to `axis`.
  static void frame(const V3& axis, V3& e1, V3& e2) {
    const V3 up = std::abs(axis.z()) < 0.9f ? V3(0, 0, 1) : V3(1, 0, 0);
    e1 = axis.cross(up).normalized();
    e2 = axis.cross(e1).normalized();
  }
  std::vector<std::uint32_t> ring(const V3& centre, const V3& axis, float r, int sides, const V3& c) {
    V3 e1, e2;
    frame(axis, e1, e2);
    std::vector<std::uint32_t> out;
    for (int i = 0; i < sides; ++i) {
      const float a = 2.0f * static_cast<float>(M_PI) * i / sides;
      out.push_back(vertex(centre + r * (std::cos(a) * e1 + std::sin(a) * e2), c));
    }
    return out;
  }
  // Open tapered tube from `a` to `b`: 2 * sides triangles.
  void tube(const V3& a, const V3& b, float r0, float r1, int sides, const V3& c0, const V3& c1) {
    const V3 axis = (b - a).normalized();
    const auto lo = ring(a, axis, r0, sides, c0), hi = ring(b, axis, r1, sides, c1);
    for (int i = 0; i < sides; ++i) quad(lo[i], lo[(i + 1) % sides], hi[(i + 1) % sides], hi[i]);
  }
  // Closed spindle from `a` to `b`, widest at 40 %: 2 * sides triangles.
  void spindle(const V3& a, const V3& b, float r, int sides, const V3& c) {
    const V3 axis = (b - a).normalized();
    const auto mid = ring(a + 0.4f * (b - a), axis, r, sides, c);
    const auto bottom = vertex(a, c * 0.85f), top = vertex(b, c * 1.1f);
    for (int i = 0; i < sides; ++i) {
      tri(bottom, mid[(i + 1) % sides], mid[i]);
      tri(top, mid[i], mid[(i + 1) % sides]);
    }
  }

  // Closed thin tetrahedron from `a` to `b` (4 triangles), widest at `at`:
  // a stem and its flower spike in one shape that shows from every side under
  // back-face culling. Colour runs from `c0` at `a` to `c` at the widest part.
  void thin_tetra(const V3& a, const V3& b, float at, float r, const V3& c0, const V3& c) {
    const V3 axis = (b - a).normalized();
    V3 e1, e2;
    frame(axis, e1, e2);
    // Two side corners a quarter turn apart, centred on the axis.
    const V3 w = a + at * (b - a) - (r / 3.0f) * (e1 + e2);
    const V3 p[4] = {a, w + r * e1, w + r * e2, b};
    const std::uint32_t v[4] = {vertex(p[0], c0), vertex(p[1], c), vertex(p[2], c * 0.95f), vertex(p[3], c * 1.1f)};
    const V3 centre = (p[0] + p[1] + p[2] + p[3]) / 4.0f;
    constexpr int faces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    for (const auto& f : faces) {
      const V3 n = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);
      // Wind each face outward (counter-clockwise seen from outside).
      if (n.dot(p[f[0]] - centre) >= 0) {
        tri(v[f[0]], v[f[1]], v[f[2]]);
      } else {
        tri(v[f[0]], v[f[2]], v[f[1]]);
      }
    }
  }

  Mesh mesh;
};

struct Stem {
  V3 base, tip;
};

struct LavenderLod {
  int dome_rings, dome_segments, trunk_sides, branches, stems, stem_sides, spike_sides;
  float stem_radius, spike_radius;
  bool thin;  // each stem (or spike) as one closed 4-triangle tetrahedron
};

// Fine, medium and coarse: the coarse one keeps the spikes where the fine
// one has them, so the silhouette does not jump between levels. Medium and
// coarse draw each stem with its spike (coarse: the spike alone) as one thin
// tetrahedron, a third of the triangles of a tube plus a spindle.
constexpr LavenderLod kLavenderLods[3] = {
    {6, 16, 6, 4, 0, 3, 4, 0.004f, 0.011f, false},
    {3, 10, 5, 0, 0, 0, 0, 0.0f, 0.016f, true},
    {2, 7, 3, 0, 0, 0, 0, 0.0f, 0.026f, true},
};

struct LavenderStyle {
  int stems[3];          // per LOD
  float tilt_min_deg, tilt_max_deg;
  float spike_share;     // part of the stem carrying flowers
  V3 flower;
};

LavenderStyle style_of(lavender::field::GrowthStage stage) {
  using lavender::field::GrowthStage;
  switch (stage) {
    case GrowthStage::kYoung:
      return {{60, 20, 6}, 0, 20, 0.18f, V3(0.50f, 0.52f, 0.58f)};  // grey-green buds with a violet cast
    case GrowthStage::kMature:
      return {{118, 32, 7}, 0, 28, 0.30f, V3(0.60f, 0.50f, 0.78f)};
    case GrowthStage::kBlooming:
      return {{120, 32, 7}, 18, 58, 0.38f, V3(0.50f, 0.32f, 0.74f)};
  }
  return {{118, 32, 7}, 0, 28, 0.30f, V3(0.60f, 0.50f, 0.78f)};
}

struct Made {
  std::string name, kind, group;
  Mesh lods[3];
  float core_radius;
};

// A weed model to fill in, and the random stream its shape is drawn from.
Made weed(const std::string& group, int variant, float core_radius, Rng& rng) {
  Made out;
  out.name = "weed_" + group + "_" + std::to_string(variant);
  out.kind = "weed";
  out.group = group;
  out.core_radius = core_radius;
  rng = Rng(2024).stream(out.name);
  return out;
}

Made make_lavender(lavender::field::GrowthStage stage, int variant) {
  const auto shape = lavender::field::stage_shape(stage);
  const LavenderStyle style = style_of(stage);
  Made out;
  out.group = lavender::field::stage_name(stage);
  out.name = "lavender_" + out.group + "_" + std::to_string(variant);
  out.kind = "crop";
  out.core_radius = static_cast<float>(shape.core_radius_m);
  Rng rng = Rng(2024).stream(out.name);

  const float height = static_cast<float>(shape.height_m) * (0.95f + 0.05f * variant);
  const float reach = static_cast<float>(shape.canopy_diameter_m) / 2;
  const float rx = static_cast<float>(shape.foliage_diameter_m) / 2;
  const float dome_top = 0.55f * height, dome_base = 0.04f;
  const float rz = dome_top - dome_base;

  // The stems, drawn once for all LODs: bases on the upper dome, tilted outward.
  std::vector<Stem> stems;
  for (int i = 0; i < style.stems[0]; ++i) {
    const float az = static_cast<float>(rng.uniform(0, 2 * M_PI));
    const float polar = static_cast<float>(rng.uniform(0, 1.05));  // from the top, rad
    const V3 base(rx * 0.85f * std::sin(polar) * std::cos(az), rx * 0.85f * std::sin(polar) * std::sin(az),
                  dome_base + rz * 0.85f * std::cos(polar));
    const float tilt = static_cast<float>(rng.uniform(style.tilt_min_deg, style.tilt_max_deg) * M_PI / 180) *
                       (0.5f + 0.5f * polar / 1.05f);
    const float az_tip = az + static_cast<float>(rng.normal(0, 0.2));
    const V3 dir(std::sin(tilt) * std::cos(az_tip), std::sin(tilt) * std::sin(az_tip), std::cos(tilt));
    float len = (height * static_cast<float>(rng.uniform(0.86, 1.0)) - base.z()) / dir.z();
    const float base_r = base.head<2>().norm();
    if (dir.head<2>().norm() > 1e-4f) len = std::min(len, (reach * 0.97f - base_r) / dir.head<2>().norm());
    stems.push_back({base, base + std::max(len, 0.05f) * dir});
  }
  // Bumps of the foliage dome, drawn per LOD from their own stream.
  for (int lod = 0; lod < 3; ++lod) {
    const LavenderLod& L = kLavenderLods[lod];
    Rng bumps = rng.stream("dome " + std::to_string(lod));
    Builder b;
    // Dome: a top vertex, then rings down to the base.
    const auto top = b.vertex(V3(0, 0, dome_top), kFoliage * 1.08f);
    std::vector<std::vector<std::uint32_t>> rings;
    for (int r = 1; r <= L.dome_rings; ++r) {
      const float polar = static_cast<float>(M_PI / 2) * r / L.dome_rings;
      std::vector<std::uint32_t> ring;
      for (int s = 0; s < L.dome_segments; ++s) {
        const float az = 2.0f * static_cast<float>(M_PI) * (s + 0.5f * (r % 2)) / L.dome_segments;
        const float k = 1.0f + static_cast<float>(bumps.uniform(-0.08, 0.08));
        const float shade = 0.8f + 0.25f * std::cos(polar) + static_cast<float>(bumps.uniform(-0.05, 0.05));
        ring.push_back(b.vertex(V3(k * rx * std::sin(polar) * std::cos(az), k * rx * std::sin(polar) * std::sin(az),
                                   dome_base + k * rz * std::cos(polar)),
                                kFoliage * shade));
      }
      rings.push_back(std::move(ring));
    }
    const int n = L.dome_segments;
    for (int s = 0; s < n; ++s) b.tri(top, rings[0][s], rings[0][(s + 1) % n]);
    for (std::size_t r = 1; r < rings.size(); ++r) {
      // Odd rings are rotated half a segment: a band of triangles, not quads.
      const bool odd = r % 2 == 1;
      for (int s = 0; s < n; ++s) {
        const auto a = rings[r - 1][s], a1 = rings[r - 1][(s + 1) % n];
        const auto c = rings[r][s], c1 = rings[r][(s + 1) % n];
        if (odd) {
          b.tri(a, c, a1), b.tri(a1, c, c1);
        } else {
          b.tri(a, c, c1), b.tri(a, c1, a1);
        }
      }
    }
    // Woody core and, at the fine level, the branches it splits into.
    const float trunk_top = 0.45f * dome_top;
    b.tube(V3(0, 0, 0), V3(0, 0, trunk_top), out.core_radius, 0.6f * out.core_radius, L.trunk_sides, kWood * 0.85f, kWood);
    for (int i = 0; i < L.branches; ++i) {
      const float az = 2.0f * static_cast<float>(M_PI) * (i + 0.3f) / L.branches;
      b.tube(V3(0, 0, 0.7f * trunk_top), V3(0.55f * rx * std::cos(az), 0.55f * rx * std::sin(az), 0.8f * dome_top),
             0.3f * out.core_radius, 0.15f * out.core_radius, 4, kWood, kWood * 1.1f);
    }
    const int count = std::min<int>(style.stems[lod], static_cast<int>(stems.size()));
    for (int i = 0; i < count; ++i) {
      // Spread the subset over the whole list so coarse levels keep the outline.
      const Stem& st = stems[static_cast<std::size_t>(i) * stems.size() / count];
      const V3 spike_start = st.tip - style.spike_share * (st.tip - st.base) * (lod == 2 ? 1.4f : 1.0f);
      const float tone = static_cast<float>(rng.stream("tone").stream(std::to_string(i)).uniform(0.9, 1.1));
      if (L.thin) {
        if (lod == 1) {
          // Stem and spike in one, widest where the spindle was (40 % up the spike).
          // The base colour overshoots green so the stalk reads green up to the spike.
          const V3 flower = style.flower * tone;
          b.thin_tetra(st.base, st.tip, 1.0f - 0.6f * style.spike_share, L.spike_radius, 2.2f * kStem * 0.9f - 1.2f * flower,
                       flower);
        } else {
          b.thin_tetra(spike_start, st.tip, 0.4f, L.spike_radius, style.flower * 0.85f * tone, style.flower * tone);
        }
        continue;
      }
      if (L.stem_sides > 0) b.tube(st.base, spike_start, L.stem_radius, L.stem_radius * 0.8f, L.stem_sides, kStem * 0.9f, kStem);
      b.spindle(spike_start, st.tip, L.spike_radius, L.spike_sides, style.flower * tone);
    }
    out.lods[lod] = std::move(b.mesh);
  }
  return out;
}

Made make_grass(int variant) {
  Rng rng(0);
  Made out = weed("grass", variant, 0.035f, rng);
  const float height = 0.9f + 0.1f * variant;
  struct Blade {
    float az, tilt, bend, h, w;
  };
  std::vector<Blade> blades;
  for (int i = 0; i < 240; ++i) {
    blades.push_back({static_cast<float>(rng.uniform(0, 2 * M_PI)), static_cast<float>(rng.uniform(0.03, 0.3)),
                      static_cast<float>(rng.uniform(0.05, 0.35)), height * static_cast<float>(rng.uniform(0.55, 1.0)),
                      static_cast<float>(rng.uniform(0.008, 0.014))});
  }
  const int counts[3] = {240, 80, 40}, segments[3] = {4, 2, 1};
  for (int lod = 0; lod < 3; ++lod) {
    Builder b;
    for (int i = 0; i < counts[lod]; ++i) {
      const Blade& bl = blades[static_cast<std::size_t>(i) * blades.size() / counts[lod]];
      const V3 out_dir(std::cos(bl.az), std::sin(bl.az), 0), side(-std::sin(bl.az), std::cos(bl.az), 0);
      const V3 root = out.core_radius * 0.8f * out_dir;
      // A blade bends outward more towards its tip; quads, then a tip triangle.
      std::vector<std::uint32_t> left, right;
      V3 p = root;
      const int m = segments[lod];
      const float step = bl.h / m;
      for (int k = 0; k < m; ++k) {
        const float t = static_cast<float>(k) / m;
        const float w = bl.w * (1 - t) * (lod == 2 ? 2.0f : 1.0f);
        const V3 c = kGrassBase * (1 - t) + kGrassTip * t;
        left.push_back(b.vertex(p - w * side, c));
        right.push_back(b.vertex(p + w * side, c));
        const float angle = bl.tilt + bl.bend * (t + 1.0f / m);
        p += step * (std::sin(angle) * out_dir + V3(0, 0, std::cos(angle)));
      }
      const auto tip = b.vertex(p, kGrassTip);
      for (int k = 0; k + 1 < m; ++k) b.quad(left[k], right[k], right[k + 1], left[k + 1]);
      b.tri(left[m - 1], right[m - 1], tip);
    }
    out.lods[lod] = std::move(b.mesh);
  }
  return out;
}

Made make_broadleaf(int variant) {
  Rng rng(0);
  Made out = weed("broadleaf", variant, 0.015f, rng);
  const float height = 0.6f + 0.08f * variant;
  struct Leaf {
    float z, az, len, width, droop;
  };
  std::vector<Leaf> leaves;
  for (int i = 0; i < 40; ++i) {
    const float t = static_cast<float>(i) / 40;
    leaves.push_back({height * (0.08f + 0.85f * t), static_cast<float>(i * 2.4 + rng.normal(0, 0.2)),
                      static_cast<float>((0.22 - 0.12 * t) * rng.uniform(0.8, 1.2)), static_cast<float>(rng.uniform(0.04, 0.07)),
                      static_cast<float>(rng.uniform(0.1, 0.5))});
  }
  const int counts[3] = {40, 20, 10}, segments[3] = {4, 2, 2}, sides[3] = {6, 4, 3};
  for (int lod = 0; lod < 3; ++lod) {
    Builder b;
    b.tube(V3(0, 0, 0), V3(0, 0, height), out.core_radius, 0.4f * out.core_radius, sides[lod], kLeaf * 0.8f, kLeaf);
    for (int i = 0; i < counts[lod]; ++i) {
      const Leaf& l = leaves[static_cast<std::size_t>(i) * leaves.size() / counts[lod]];
      const V3 out_dir(std::cos(l.az), std::sin(l.az), 0), side(-std::sin(l.az), std::cos(l.az), 0);
      const float shade = static_cast<float>(rng.uniform(0.85, 1.15));
      // Midrib from the stem outward, drooping; the blade is widest in the middle.
      const int m = segments[lod];
      std::vector<std::uint32_t> mid, left, right;
      for (int k = 0; k <= m; ++k) {
        const float t = static_cast<float>(k) / m;
        const V3 p = V3(0, 0, l.z) + l.len * t * out_dir + V3(0, 0, 0.3f * l.len * t - l.droop * l.len * t * t);
        const float w = l.width * std::sin(static_cast<float>(M_PI) * t) * (lod > 0 ? 1.2f : 1.0f);
        mid.push_back(b.vertex(p + V3(0, 0, 0.01f * std::sin(static_cast<float>(M_PI) * t)), kLeaf * shade * 1.1f));
        left.push_back(b.vertex(p - w * side, kLeaf * shade));
        right.push_back(b.vertex(p + w * side, kLeaf * shade));
      }
      for (int k = 0; k < m; ++k) {
        b.quad(left[k], mid[k], mid[k + 1], left[k + 1]);
        b.quad(mid[k], right[k], right[k + 1], mid[k + 1]);
      }
    }
    out.lods[lod] = std::move(b.mesh);
  }
  return out;
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", x);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out_dir;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--out") out_dir = argv[i + 1];
  }
  if (out_dir.empty()) {
    std::cerr << "usage: lavender-meshgen --out DIR\n";
    return 2;
  }
  std::vector<Made> models;
  for (auto stage : {lavender::field::GrowthStage::kYoung, lavender::field::GrowthStage::kMature,
                     lavender::field::GrowthStage::kBlooming}) {
    for (int v = 0; v < 3; ++v) models.push_back(make_lavender(stage, v));
  }
  for (int v = 0; v < 2; ++v) models.push_back(make_grass(v));
  for (int v = 0; v < 2; ++v) models.push_back(make_broadleaf(v));

  std::ostringstream manifest;
  manifest << "# The shipped catalogue of plant and weed models (docs/catalogue.md).\n"
           << "# Written by tools/meshgen (see README.md); do not edit.\n"
           << "# Sizes are measured from the fine mesh at scale 1 (base at the origin, z up).\n"
           << "description: \"lavender at three growth stages, grass and broadleaf weeds: lavender-meshgen --out "
              "assets/plants\"\nmodels:\n";
  try {
    for (const Made& m : models) {
      std::string lods, tris;  // the medium and coarse files; every level's triangles
      for (int lod = 0; lod < 3; ++lod) {
        const Mesh& mesh = m.lods[lod];
        if (mesh.triangle_count() > static_cast<std::size_t>(kMaxTriangles[lod])) {
          std::cerr << "lavender-meshgen: " << m.name << " lod " << lod << " has " << mesh.triangle_count()
                    << " triangles, more than " << kMaxTriangles[lod] << "\n";
          return 1;
        }
        const std::string file = m.name + "_lod" + std::to_string(lod) + ".ply";
        lavender::mesh::write_ply(out_dir / file, mesh, "lavender-meshgen " + m.name + " lod " + std::to_string(lod));
        if (lod > 0) lods += (lod > 1 ? ", " : "") + file;
        tris += (lod ? ", " : "") + std::to_string(mesh.triangle_count());
      }
      float height = 0, canopy = 0;
      for (const auto& p : m.lods[0].positions) {
        height = std::max(height, p.z());
        canopy = std::max(canopy, p.head<2>().norm());
      }
      manifest << "  - name: " << m.name << "\n    kind: " << m.kind << "\n    group: " << m.group << "\n    mesh: " << m.name
               << "_lod0.ply\n    lods: [" << lods << "]  # triangles: " << tris << "\n    height_m: " << num(height)
               << "\n    canopy_radius_m: " << num(canopy) << "\n    core: {radius_m: " << num(m.core_radius) << "}\n";
      std::cout << m.name << ": triangles " << tris << ", height " << num(height) << " m, canopy radius " << num(canopy)
                << " m\n";
    }
    lavender::io::write_file_atomic(out_dir / "models.yaml", manifest.str());
  } catch (const std::exception& e) {
    std::cerr << "lavender-meshgen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
