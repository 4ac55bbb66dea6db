// Beyond about 7 m a plant covers under 15 x 10 pixels at 224 x 224, where
// the coarse mesh's 55 triangles cost several times as much as a lathe for
// the same pixels (llvmpipe's cost is per triangle, whatever its size); the
// lathe's silhouette is the plant's, give or take a pixel: 5 segments there,
// 3 past 14 m (under 7 pixels), where a row start sees a thousand plants.
// The lathes and the back-face test (far_mesh.h). Threading: pure functions.
#include "far_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "vertex.h"

namespace lavender::render {

mesh::Mesh far_mesh(const mesh::Mesh& coarse, Reach reach, int segments) {
  const auto kSegments = static_cast<std::uint32_t>(segments);
  const float widen = float(M_PI / (segments * std::sin(M_PI / segments)));
  Eigen::AlignedBox3f box;
  for (const auto& p : coarse.positions) box.extend(p);
  const Eigen::Vector2f c = box.center().head<2>();
  const float z0 = box.min().z(), h = box.max().z() - z0;
  constexpr std::size_t kHeights = 3;
  const std::array<float, kHeights> heights = {0.0f, 0.55f, 1.0f};  // of h; the last is the apex
  std::array<float, kHeights> radius{}, radius_sum{};
  std::array<Eigen::Vector3f, kHeights> colour;
  std::array<int, kHeights> count{};
  colour.fill(Eigen::Vector3f::Zero());
  for (std::size_t i = 0; i < coarse.positions.size(); ++i) {
    const Eigen::Vector3f& p = coarse.positions[i];
    const float t = h > 0 ? (p.z() - z0) / h : 0.0f;
    // The nearest ring takes the vertex's colour and reach.
    std::size_t ring = 0;
    for (std::size_t r = 1; r < heights.size(); ++r) {
      if (std::abs(t - heights[r]) < std::abs(t - heights[ring])) ring = r;
    }
    radius[ring] = std::max(radius[ring], (p.head<2>() - c).norm());
    radius_sum[ring] += (p.head<2>() - c).norm();
    colour[ring] += i < coarse.colours.size() ? coarse.colours[i] : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
    ++count[ring];
  }
  for (std::size_t r = 0; r < heights.size(); ++r) {
    colour[r] = count[r] > 0 ? Eigen::Vector3f(colour[r] / float(count[r])) : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
    if (reach == Reach::kMean && count[r] > 0) radius[r] = radius_sum[r] / float(count[r]);
  }
  for (float& r : radius) r *= widen;
  // A ring no vertex came near takes its neighbours' size and colour.
  for (std::size_t r = 0; r < heights.size(); ++r) {
    if (count[r] > 0) continue;
    const std::size_t n = r > 0 ? r - 1 : r + 1;
    radius[r] = radius[n];
    colour[r] = colour[n];
  }
  mesh::Mesh m;
  m.source = coarse.source + " (" + std::to_string(segments) + "-segment far level)";
  for (std::size_t r = 0; r + 1 < heights.size(); ++r) {
    for (std::uint32_t k = 0; k < kSegments; ++k) {
      const float a = float(2 * M_PI) * float(k) / kSegments;
      m.positions.emplace_back(c.x() + radius[r] * std::cos(a), c.y() + radius[r] * std::sin(a), z0 + heights[r] * h);
      m.normals.push_back(Eigen::Vector3f(std::cos(a), std::sin(a), 0.5f * float(r)).normalized());
      m.colours.push_back(colour[r]);
    }
  }
  const auto apex = static_cast<std::uint32_t>(m.positions.size());
  m.positions.emplace_back(c.x(), c.y(), z0 + h);
  m.normals.emplace_back(0.0f, 0.0f, 1.0f);
  m.colours.push_back(colour[kHeights - 1]);
  for (std::uint32_t r = 0; r + 2 < heights.size(); ++r) {
    for (std::uint32_t k = 0; k < kSegments; ++k) {
      const std::uint32_t a = r * kSegments + k, b = r * kSegments + (k + 1) % kSegments;
      m.indices.insert(m.indices.end(), {a, b, b + kSegments, a, b + kSegments, a + kSegments});
    }
  }
  const std::uint32_t top = (kHeights - 2) * kSegments;
  for (std::uint32_t k = 0; k < kSegments; ++k) {
    m.indices.insert(m.indices.end(), {top + k, top + (k + 1) % kSegments, apex});
  }
  return m;
}

Eigen::Vector3f mean_texture_colour(const mesh::Texture& texture, float cutoff) {
  std::array<double, 256> linear{};
  for (std::size_t i = 0; i < linear.size(); ++i) linear[i] = decode_srgb(float(i) / 255.0f);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i + 3 < texture.rgba.size(); i += 4) {
    if (float(texture.rgba[i + 3]) < cutoff * 255.0f) continue;
    sum += Eigen::Vector3d(linear[texture.rgba[i]], linear[texture.rgba[i + 1]], linear[texture.rgba[i + 2]]);
    ++n;
  }
  return n > 0 ? Eigen::Vector3f((sum / double(n)).cast<float>()) : Eigen::Vector3f::Ones();
}

mesh::Mesh texture_colours(const mesh::Mesh& m) {
  mesh::Mesh out = m;
  if (out.colours.size() != out.positions.size()) out.colours.resize(out.positions.size(), {0.6f, 0.6f, 0.6f});
  for (const mesh::Part& part : m.parts) {
    if (part.material < 0) continue;
    const mesh::Material& material = m.materials[std::size_t(part.material)];
    if (!material.base_colour) continue;
    const Eigen::Vector3f mean =
        mean_texture_colour(*material.base_colour, material.alpha_test ? material.alpha_cutoff : 0.0f);
    // A vertex shared by two parts takes the last one's.
    for (std::uint32_t k = part.first_index; k < part.first_index + part.index_count; ++k) {
      const std::uint32_t v = m.indices[k];
      const Eigen::Vector3f own = v < m.colours.size() ? m.colours[v] : Eigen::Vector3f(0.6f, 0.6f, 0.6f);
      for (int c = 0; c < 3; ++c) out.colours[v][c] = encode_srgb(decode_srgb(own[c]) * mean[c]);
    }
  }
  out.uvs.clear();
  out.materials.clear();
  out.parts.clear();
  return out;
}

bool outward_oriented(const mesh::Mesh& m) {
  std::vector<std::uint64_t> edges;
  edges.reserve(m.indices.size());
  double volume = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const std::uint32_t i[3] = {m.indices[t], m.indices[t + 1], m.indices[t + 2]};
    for (int k = 0; k < 3; ++k) edges.push_back(std::uint64_t(i[k]) << 32 | i[(k + 1) % 3]);
    const Eigen::Vector3d a = m.positions[i[0]].cast<double>(), b = m.positions[i[1]].cast<double>(),
                          c = m.positions[i[2]].cast<double>();
    volume += a.dot(b.cross(c)) / 6;
  }
  std::sort(edges.begin(), edges.end());
  return volume > 0 && std::adjacent_find(edges.begin(), edges.end()) == edges.end();
}

}  // namespace lavender::render
