// write_gltf_plant (gltf_plant.h).
#include "gltf_plant.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lavender/html/text.h"

namespace lavender::testing {
namespace {

struct V3 {
  float x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(float s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 unit(V3 a) { return (1.0f / std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z)) * a; }

// Quads in glTF's frame (y up), each with its uv rectangle.
struct Geometry {
  std::vector<V3> positions, normals;
  std::vector<float> uvs;
  std::vector<std::uint16_t> indices;

  // Corners base-left, base-right, tip-right, tip-left; v = 1 at the base
  // (the image's last row), 0 at the tip.
  void quad(V3 base, V3 tip_offset, V3 across, float u0, float u1) {
    const auto first = static_cast<std::uint16_t>(positions.size());
    const V3 n = unit(cross(across, tip_offset));
    const V3 corners[4] = {base + -0.5f * across, base + 0.5f * across, base + tip_offset + 0.5f * across,
                           base + tip_offset + -0.5f * across};
    const float uv[8] = {u0, 1, u1, 1, u1, 0, u0, 0};
    for (int k = 0; k < 4; ++k) {
      positions.push_back(corners[k]);
      normals.push_back(n);
      uvs.insert(uvs.end(), {uv[2 * k], uv[2 * k + 1]});
    }
    for (int k : {0, 1, 2, 0, 2, 3}) indices.push_back(static_cast<std::uint16_t>(first + k));
  }
};

Geometry plant_geometry(const GltfPlant& p) {
  Geometry g;
  const float h = static_cast<float>(p.height_m), L = static_cast<float>(p.leaf_length_m);
  // The stem: two crossed quads on the texture's opaque midrib.
  const float stem_top = 0.6f * h;
  g.quad({0, 0, 0}, {0, stem_top, 0}, {0.02f, 0, 0}, 0.48f, 0.52f);
  g.quad({0, 0, 0}, {0, stem_top, 0}, {0, 0, 0.02f}, 0.48f, 0.52f);
  // Leaves on a golden-angle spiral, rising 35 degrees, from 10 % of the
  // height to where their tips reach the top.
  const float rise = 0.61f, tip_rise = L * std::sin(rise);
  for (int k = 0; k < p.leaves; ++k) {
    const float a = 2.39996f * float(k);
    const float attach = 0.1f * h + (h - tip_rise - 0.1f * h) * float(k) / float(std::max(1, p.leaves - 1));
    const V3 out{std::cos(a), 0, std::sin(a)};
    const V3 tip = L * (std::cos(rise) * out + V3{0, std::sin(rise), 0});
    g.quad({0, attach, 0}, tip, 0.35f * L * V3{-out.z, 0, out.x}, 0, 1);
  }
  return g;
}

// A leaf: a green blade (lighter midrib) in an ellipse, transparent outside.
std::vector<std::uint8_t> leaf_png() {
  cv::Mat bgra(64, 32, CV_8UC4, cv::Scalar(40, 120, 50, 0));
  cv::ellipse(bgra, {16, 32}, {15, 31}, 0, 0, 360, cv::Scalar(40, 130, 55, 255), cv::FILLED);
  cv::line(bgra, {16, 0}, {16, 63}, cv::Scalar(110, 190, 130, 255), 2);
  std::vector<std::uint8_t> png;
  cv::imencode(".png", bgra, png);
  return png;
}

template <class T>
void append(std::string& bytes, const std::vector<T>& values) {
  const auto* p = reinterpret_cast<const char*>(values.data());
  bytes.append(p, p + values.size() * sizeof(T));
  bytes.resize((bytes.size() + 3) / 4 * 4, '\0');  // 4-byte aligned views
}

}  // namespace

std::filesystem::path write_gltf_plant(const std::filesystem::path& dir, const std::string& name, const GltfPlant& plant) {
  const Geometry g = plant_geometry(plant);
  std::string bin;
  nlohmann::json views = nlohmann::json::array();
  const auto view = [&](const auto& values) {
    const std::size_t offset = bin.size();
    append(bin, values);
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(values[0])}});
    return views.size() - 1;
  };
  V3 lo{1e9f, 1e9f, 1e9f}, hi{-1e9f, -1e9f, -1e9f};
  for (const V3& q : g.positions) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
  }
  const std::size_t n = g.positions.size();
  nlohmann::json accessors = nlohmann::json::array();
  accessors.push_back({{"bufferView", view(g.positions)}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"},
                       {"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}});
  accessors.push_back({{"bufferView", view(g.normals)}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
  accessors.push_back({{"bufferView", view(g.uvs)}, {"componentType", 5126}, {"count", n}, {"type", "VEC2"}});
  accessors.push_back({{"bufferView", view(g.indices)}, {"componentType", 5123}, {"count", g.indices.size()},
                       {"type", "SCALAR"}});
  const std::vector<std::uint8_t> png = leaf_png();
  nlohmann::json image;
  if (plant.glb) {
    image = {{"bufferView", view(png)}, {"mimeType", "image/png"}};
  } else {
    image = {{"uri", name + "_leaf.png"}};
    std::ofstream(dir / (name + "_leaf.png"), std::ios::binary).write(reinterpret_cast<const char*>(png.data()),
                                                                       std::streamsize(png.size()));
  }
  nlohmann::json buffer = {{"byteLength", bin.size()}};
  if (!plant.glb) buffer["uri"] = html::data_uri("application/octet-stream", bin);
  const nlohmann::json doc = {
      {"asset", {{"version", "2.0"}, {"generator", "lavender tests"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"name", name}}}},
      {"meshes",
       {{{"primitives",
          {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}}, {"indices", 3}, {"material", 0}}}}}}},
      {"materials",
       {{{"name", "leaf"},
         {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0}}},
         {"alphaMode", "MASK"},
         {"alphaCutoff", 0.5},
         {"doubleSided", true}}}},
      {"textures", {{{"source", 0}}}},
      {"images", {image}},
      {"buffers", {buffer}},
      {"bufferViews", views},
      {"accessors", accessors}};
  if (!plant.glb) {
    const std::filesystem::path file = dir / (name + ".gltf");
    std::ofstream(file) << doc.dump(1);
    return file;
  }
  // .glb: header, the JSON chunk (space-padded), the BIN chunk.
  std::string json = doc.dump();
  json.resize((json.size() + 3) / 4 * 4, ' ');
  const auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string out = u32(0x46546C67) + u32(2) + u32(std::uint32_t(12 + 8 + json.size() + 8 + bin.size())) +
                          u32(std::uint32_t(json.size())) + u32(0x4E4F534A) + json + u32(std::uint32_t(bin.size())) +
                          u32(0x004E4942) + bin;
  const std::filesystem::path file = dir / (name + ".glb");
  std::ofstream(file, std::ios::binary) << out;
  return file;
}

}  // namespace lavender::testing
