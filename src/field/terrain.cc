#include "terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lavender::field {
namespace {

// Bilinear weights of a world point on the grid, clamped to its edges.
struct Cell {
  int ix0, iy0, ix1, iy1;
  double tx, ty;
};

Cell locate(const Terrain& t, double x, double y) {
  const double gx = std::clamp((x - t.origin_x_m) / t.cell_m, 0.0, static_cast<double>(t.nx - 1));
  const double gy = std::clamp((y - t.origin_y_m) / t.cell_m, 0.0, static_cast<double>(t.ny - 1));
  Cell c;
  c.ix0 = std::min(static_cast<int>(gx), t.nx - 1);
  c.iy0 = std::min(static_cast<int>(gy), t.ny - 1);
  c.ix1 = std::min(c.ix0 + 1, t.nx - 1);
  c.iy1 = std::min(c.iy0 + 1, t.ny - 1);
  c.tx = gx - c.ix0;
  c.ty = gy - c.iy0;
  return c;
}

// The four corner samples of a cell, blended.
template <class T>
T blend(const std::vector<T>& v, int nx, const Cell& c) {
  const auto tx = static_cast<float>(c.tx), ty = static_cast<float>(c.ty);
  const auto at = [&](int ix, int iy) -> const T& { return v[static_cast<std::size_t>(iy) * nx + ix]; };
  return (at(c.ix0, c.iy0) * (1 - tx) + at(c.ix1, c.iy0) * tx) * (1 - ty) +
         (at(c.ix0, c.iy1) * (1 - tx) + at(c.ix1, c.iy1) * tx) * ty;
}

}  // namespace

double Terrain::height_at(double x, double y) const {
  if (nx <= 0 || ny <= 0 || height_m.empty()) return 0.0;
  return blend(height_m, nx, locate(*this, x, y));
}

Eigen::Vector3f Terrain::colour_at(double x, double y) const {
  if (nx <= 0 || ny <= 0 || colour.empty()) return {0.5f, 0.5f, 0.5f};
  return blend(colour, nx, locate(*this, x, y));
}

namespace detail {
namespace {

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Value noise: normal samples on a lattice, smoothly interpolated.
class Lattice {
 public:
  Lattice(const Eigen::AlignedBox2d& box, double step, Rng rng)
      : x0_(box.min().x()), y0_(box.min().y()), step_(step) {
    gx_ = static_cast<int>(std::ceil(box.sizes().x() / step)) + 2;
    gy_ = static_cast<int>(std::ceil(box.sizes().y() / step)) + 2;
    v_.resize(static_cast<std::size_t>(gx_) * gy_);
    for (auto& x : v_) x = rng.normal(0, 1);
  }
  double at(double x, double y) const {
    const double fx = std::clamp((x - x0_) / step_, 0.0, gx_ - 1.001);
    const double fy = std::clamp((y - y0_) / step_, 0.0, gy_ - 1.001);
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const double tx = smoothstep(0, 1, fx - ix), ty = smoothstep(0, 1, fy - iy);
    const auto g = [&](int i, int j) { return v_[static_cast<std::size_t>(j) * gx_ + i]; };
    return (g(ix, iy) * (1 - tx) + g(ix + 1, iy) * tx) * (1 - ty) + (g(ix, iy + 1) * (1 - tx) + g(ix + 1, iy + 1) * tx) * ty;
  }

 private:
  double x0_, y0_, step_;
  int gx_ = 0, gy_ = 0;
  std::vector<double> v_;
};

// Rescales samples to mean 0 and standard deviation 1 (left alone if flat).
void standardise(std::vector<double>& v) {
  double mean = 0, sq = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (double x : v) sq += (x - mean) * (x - mean);
  const double sd = std::sqrt(sq / static_cast<double>(v.size()));
  for (double& x : v) x = sd > 0 ? (x - mean) / sd : 0.0;
}

Eigen::Vector3f rgb(const std::vector<double>& c) {
  return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
}

}  // namespace

Terrain terrain_grid(const TerrainSpec& ts, const Eigen::AlignedBox2d& box) {
  Terrain t;
  t.cell_m = ts.cell_m;
  t.origin_x_m = box.min().x();
  t.origin_y_m = box.min().y();
  t.nx = static_cast<int>(std::ceil(box.sizes().x() / ts.cell_m)) + 1;
  t.ny = static_cast<int>(std::ceil(box.sizes().y() / ts.cell_m)) + 1;
  return t;
}

Terrain make_terrain(const WorldSpec& spec, const RowFrame& frame, const Eigen::AlignedBox2d& box, const Rng& rng) {
  const TerrainSpec& ts = spec.terrain;
  const RowsSpec& rs = spec.rows;
  Terrain t = terrain_grid(ts, box);
  const std::size_t n = static_cast<std::size_t>(t.nx) * t.ny;

  const Lattice coarse(box, ts.roughness_length_m, rng.stream("terrain.roughness"));
  const Lattice fine(box, ts.roughness_length_m / 3, rng.stream("terrain.roughness.fine"));
  const Lattice soil(box, 0.3, rng.stream("terrain.soil"));
  const Lattice grass(box, 1.5, rng.stream("terrain.grass"));
  const Lattice grass_tone(box, 0.2, rng.stream("terrain.grass.tone"));

  std::vector<double> rough(n), bed(n), soil_tone(n), grass_score(n), tone(n);
  const double half_top = ts.bed_width_m / 2, half_pitch = rs.pitch_m / 2;
  for (int iy = 0; iy < t.ny; ++iy) {
    for (int ix = 0; ix < t.nx; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * t.nx + ix;
      const double x = t.origin_x_m + ix * t.cell_m, y = t.origin_y_m + iy * t.cell_m;
      const Eigen::Vector2d uv = frame.to_uv({x, y});
      const double r = std::clamp(std::round(uv.y() / rs.pitch_m), 0.0, rs.count - 1.0);
      const double across = std::abs(uv.y() - r * rs.pitch_m);
      // Beds stop half a metre past the row ends, where the tractor turned.
      const double past_end = std::max(-uv.x(), uv.x() - frame.length());
      bed[i] = (1 - smoothstep(half_top, half_pitch, across)) * (1 - smoothstep(0, 0.5, past_end));
      rough[i] = coarse.at(x, y) + 0.35 * fine.at(x, y);
      soil_tone[i] = soil.at(x, y);
      // Grass keeps to the furrows and headlands, off the tilled beds.
      grass_score[i] = grass.at(x, y) - 0.8 * bed[i];
      tone[i] = grass_tone.at(x, y);
    }
  }
  standardise(rough);
  standardise(soil_tone);
  standardise(tone);

  t.height_m.resize(n);
  double mean = 0;
  for (std::size_t i = 0; i < n; ++i) mean += ts.bed_height_m * bed[i] + ts.roughness_m * rough[i];
  mean /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    t.height_m[i] = static_cast<float>(ts.bed_height_m * bed[i] + ts.roughness_m * rough[i] - mean);
  }

  // The grass threshold is the score's quantile, so patches cover the asked share.
  double threshold = std::numeric_limits<double>::infinity();
  if (ts.grass_patches >= 1) {
    threshold = -std::numeric_limits<double>::infinity();
  } else if (ts.grass_patches > 0) {
    std::vector<double> sorted = grass_score;
    const auto k = static_cast<std::size_t>((1 - ts.grass_patches) * static_cast<double>(n - 1));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end());
    threshold = sorted[k];
  }
  const Eigen::Vector3f soil_rgb = rgb(ts.soil_colour), grass_rgb = rgb(ts.grass_colour);
  t.colour.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double brightness = std::clamp(1 + ts.soil_variation * std::clamp(soil_tone[i], -2.5, 2.5), 0.0, 2.0);
    // Tilled bed tops are drier and lighter than the furrows.
    Eigen::Vector3f c = soil_rgb * static_cast<float>(brightness * (0.93 + 0.07 * bed[i]));
    const double g = std::isinf(threshold) ? (threshold < 0 ? 1.0 : 0.0) : smoothstep(threshold, threshold + 0.15, grass_score[i]);
    const Eigen::Vector3f gc = grass_rgb * static_cast<float>(1 + 0.12 * std::clamp(tone[i], -2.5, 2.5));
    c = c * static_cast<float>(1 - g) + gc * static_cast<float>(g);
    t.colour[i] = c.cwiseMax(0.0f).cwiseMin(1.0f);
  }
  return t;
}

}  // namespace detail
}  // namespace lavender::field
