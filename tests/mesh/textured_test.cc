// Textured models: OBJ + MTL + images and glTF (.gltf, .glb) through
// load_mesh, the files they name checked before assimp reads them, and the
// shipped PLY models loaded exactly as before textures.
#include <cstring>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <nlohmann/json.hpp>

#include "lavender/mesh/mesh.h"
#include "mesh_test_util.h"

namespace fs = std::filesystem;
using lavender::mesh::load_mesh;
using lavender::mesh::LoadOptions;
using lavender::mesh::Mesh;
using lavender::mesh::Texture;
using lavender::mesh::UpAxis;
using lavender::mesh::test::input_error_of;
using lavender::mesh::test::temp_dir;
using lavender::mesh::test::write_text;
using ::testing::HasSubstr;

namespace {

const fs::path kCropcraft = fs::path(LAVENDER_TESTDATA_DIR) / "cropcraft";

// A 4 x 4 image: top half red, bottom half blue; alpha 0 in the top-left texel when `cut_out`.
cv::Mat red_over_blue(bool cut_out) {
  cv::Mat bgra(4, 4, CV_8UC4, cv::Scalar(255, 0, 0, 255));
  bgra.rowRange(0, 2).setTo(cv::Scalar(0, 0, 255, 255));
  if (cut_out) bgra.at<cv::Vec4b>(0, 0)[3] = 0;
  return bgra;
}

std::string png_bytes(const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", image, bytes);
  return {bytes.begin(), bytes.end()};
}

// The texel under uv (Mesh::uvs' convention): 'r' or 'b' by its colour.
char texel_at(const Texture& t, const Eigen::Vector2f& uv) {
  const int x = std::clamp(static_cast<int>(uv.x() * t.width), 0, t.width - 1);
  const int y = std::clamp(static_cast<int>(uv.y() * t.height), 0, t.height - 1);
  const std::uint8_t* rgba = &t.rgba[(static_cast<std::size_t>(y) * t.width + x) * 4];
  return rgba[0] > 200 && rgba[2] < 50 ? 'r' : rgba[2] > 200 && rgba[0] < 50 ? 'b' : '?';
}

// The vertex at `p`.
std::size_t vertex_at(const Mesh& m, const Eigen::Vector3f& p) {
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    if ((m.positions[i] - p).norm() < 1e-6f) return i;
  }
  ADD_FAILURE() << "no vertex at " << p.transpose();
  return 0;
}

// A unit quad in the file's x-y plane whose vertices at y = 1 sit on the
// image's top rows, by the file format's own uv convention: the red half.
void expect_top_on_red(const Mesh& m, const Eigen::Matrix3f& to_mesh = Eigen::Matrix3f::Identity()) {
  ASSERT_TRUE(m.textured());
  ASSERT_EQ(m.uvs.size(), m.positions.size());
  const Texture& t = *m.materials.at(0).base_colour;
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(1, 1, 0),
                                  Eigen::Vector3f(0, 1, 0)}) {
    SCOPED_TRACE(p.transpose());
    // A quarter in from the corner: inside the half, away from the middle row.
    const std::size_t i = vertex_at(m, to_mesh * p);
    const Eigen::Vector2f inward(p.x() == 0 ? 0.25f : -0.25f, p.y() == 0 ? -0.25f : 0.25f);
    EXPECT_EQ(texel_at(t, m.uvs[i] + inward), p.y() == 1 ? 'r' : 'b') << "uv " << m.uvs[i].transpose();
  }
}

const char* kQuadObj =
    "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl leaf\nf 1/1 2/2 3/3 4/4\n";  // OBJ: vt v = 1 is the image's top

std::string base64(std::string_view bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t k = 0; k < bytes.size(); k += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - k);
    std::uint32_t v = 0;
    for (std::size_t j = 0; j < 3; ++j) v = (v << 8) | (j < n ? static_cast<std::uint8_t>(bytes[k + j]) : 0u);
    for (std::size_t j = 0; j < 4; ++j) out += j <= n ? kAlphabet[(v >> (18 - 6 * j)) & 63] : '=';
  }
  return out;
}

// The quad's glTF buffer: positions (vec3), texcoords (vec2: glTF's v = 0 is
// the image's top) and indices (u16).
std::string quad_buffer() {
  const float positions[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const float uvs[] = {0, 1, 1, 1, 1, 0, 0, 0};
  const std::uint16_t indices[] = {0, 1, 2, 0, 2, 3};
  std::string bytes(reinterpret_cast<const char*>(positions), sizeof positions);
  bytes.append(reinterpret_cast<const char*>(uvs), sizeof uvs);
  bytes.append(reinterpret_cast<const char*>(indices), sizeof indices);
  return bytes;
}

// A glTF document of the quad with one material of `image` (an images[] entry) and `alpha`'s keys.
nlohmann::json quad_gltf(const nlohmann::json& buffer, const nlohmann::json& image, const nlohmann::json& alpha) {
  nlohmann::json material = {{"name", "leaf"},
                             {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}};
  if (alpha.is_object()) material.update(alpha);
  return {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"material", 0}}}}}}},
      {"materials", {material}},
      {"textures", {{{"source", 0}}}},
      {"images", {image}},
      {"buffers", {buffer}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 32}},
        {{"buffer", 0}, {"byteOffset", 80}, {"byteLength", 12}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC2"}},
        {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
  };
}

// A .glb of `document` with `bin` as its BIN chunk (both padded to 4 bytes).
std::string glb(const nlohmann::json& document, std::string bin) {
  std::string json = document.dump();
  json.resize((json.size() + 3) / 4 * 4, ' ');
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  const auto word = [](std::uint32_t w) { return std::string(reinterpret_cast<const char*>(&w), 4); };
  const std::string chunks = word(static_cast<std::uint32_t>(json.size())) + word(0x4E4F534A) + json +
                             word(static_cast<std::uint32_t>(bin.size())) + word(0x004E4942) + bin;
  return "glTF" + word(2) + word(static_cast<std::uint32_t>(12 + chunks.size())) + chunks;
}

}  // namespace

TEST(Textured, Base64HelperIsBase64) {
  EXPECT_EQ(base64("M"), "TQ==");
  EXPECT_EQ(base64("Ma"), "TWE=");
  EXPECT_EQ(base64("Man"), "TWFu");
  EXPECT_EQ(base64("Many"), "TWFueQ==");
}

// OBJ's vt has v = 0 at the image's bottom; Mesh::uvs at its top.
TEST(Textured, ObjUvsPutTheImagesTopRowAtVZero) {
  const fs::path dir = temp_dir("obj_uv");
  write_text(dir / "quad.obj", kQuadObj);
  // Options before the name, and a name with a space.
  write_text(dir / "quad.mtl", "newmtl leaf\nmap_Kd -s 1 1 1 -bm 1 red over blue.png\n");
  cv::imwrite((dir / "red over blue.png").string(), red_over_blue(false));
  const Mesh m = load_mesh(dir / "quad.obj");
  expect_top_on_red(m);
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].index_count, 6u);
  EXPECT_EQ(m.materials[m.parts[0].material].name, "leaf");
  const Texture& t = *m.materials[0].base_colour;
  EXPECT_EQ(t.width, 4);
  EXPECT_EQ(t.source, (dir / "red over blue.png").string());
  EXPECT_FALSE(t.has_transparency);
  EXPECT_FALSE(m.materials[0].alpha_test);
  // No Kd: white under the texture.
  for (const auto& c : m.colours) EXPECT_EQ(c, Eigen::Vector3f::Ones());
}

TEST(Textured, AnImageTooLargeIsRefusedFromItsHeaderBeforeDecoding) {
  const fs::path dir = temp_dir("obj_huge");
  write_text(dir / "quad.obj", kQuadObj);
  write_text(dir / "quad.mtl", "newmtl leaf\nmap_Kd leaf.png\n");
  // A real image's header with its size raised to 100000 x 4 (PNG) and 4 x 60000 (JPEG).
  std::vector<std::uint8_t> png, jpeg;
  cv::imencode(".png", red_over_blue(false), png);
  png[16] = 0, png[17] = 0x01, png[18] = 0x86, png[19] = 0xA0;
  write_text(dir / "leaf.png", std::string(png.begin(), png.end()));
  EXPECT_THAT(input_error_of([&] { load_mesh(dir / "quad.obj"); }),
              HasSubstr("leaf.png: the image is 100000 x 4 px, more than 8192 px a side"));
  cv::imencode(".jpg", red_over_blue(false), jpeg);
  for (std::size_t i = 2; i + 8 < jpeg.size(); i += 2 + (jpeg[i + 2] << 8 | jpeg[i + 3])) {
    if (jpeg[i + 1] == 0xC0) {
      jpeg[i + 5] = 0xEA, jpeg[i + 6] = 0x60;  // height 60000
      break;
    }
  }
  write_text(dir / "quad.mtl", "newmtl leaf\nmap_Kd leaf.jpg\n");
  write_text(dir / "leaf.jpg", std::string(jpeg.begin(), jpeg.end()));
  EXPECT_THAT(input_error_of([&] { load_mesh(dir / "quad.obj"); }),
              HasSubstr("leaf.jpg: the image is 4 x 60000 px, more than 8192 px a side"));
}

TEST(Textured, ObjKdTintsAndMapDBecomesAlpha) {
  const fs::path dir = temp_dir("obj_map_d");
  write_text(dir / "quad.obj", kQuadObj);
  write_text(dir / "quad.mtl", "newmtl leaf\nKd 0.5 0.25 1\nmap_Kd colour.jpg\nmap_d mask.png\n");
  cv::Mat bgr(8, 8, CV_8UC3, cv::Scalar(0, 255, 0));
  cv::imwrite((dir / "colour.jpg").string(), bgr);
  cv::Mat mask(4, 4, CV_8U, cv::Scalar(255));
  mask.at<std::uint8_t>(0, 0) = 0;  // grey: the alpha, resized to the colour image's size
  cv::imwrite((dir / "mask.png").string(), mask);
  const Mesh m = load_mesh(dir / "quad.obj");
  ASSERT_TRUE(m.textured());
  const Texture& t = *m.materials[0].base_colour;
  EXPECT_EQ(t.width, 8);
  EXPECT_TRUE(t.has_transparency);
  EXPECT_EQ(t.rgba[3], 0);
  EXPECT_EQ(t.rgba.back(), 255);
  EXPECT_TRUE(m.materials[0].alpha_test);
  EXPECT_FLOAT_EQ(m.materials[0].alpha_cutoff, 0.5f);
  EXPECT_TRUE(m.colours[0].isApprox(Eigen::Vector3f(0.5f, 0.25f, 1.0f)));
  // A mask with no colour image to cut is refused, not ignored.
  write_text(dir / "quad.mtl", "newmtl leaf\nmap_d mask.png\n");
  EXPECT_THAT(input_error_of([&] { load_mesh(dir / "quad.obj"); }), HasSubstr("without a base-colour texture"));
}

TEST(Textured, FilesAnObjNamesMustExistAndBeImages) {
  const fs::path dir = temp_dir("obj_refs");
  write_text(dir / "quad.obj", kQuadObj);
  const auto error = [&] { return input_error_of([&] { load_mesh(dir / "quad.obj"); }); };
  EXPECT_THAT(error(), HasSubstr("quad.obj: mtllib 'quad.mtl': " + (dir / "quad.mtl").string() + ": no such file"));
  write_text(dir / "quad.mtl", "newmtl leaf\nmap_Kd -s 1 1 1 leaf.png\n");
  EXPECT_THAT(error(), HasSubstr("quad.mtl line 2: map_Kd 'leaf.png': " + (dir / "leaf.png").string() + ": no such file"));
  write_text(dir / "leaf.png", "this is text, not an image");
  EXPECT_THAT(error(), HasSubstr("leaf.png: not a PNG or JPEG image"));
  write_text(dir / "quad.mtl", "newmtl leaf\nmap_Kd -o 1 leaf.png\n");  // assimp would take no file: -o takes three
  EXPECT_THAT(error(), HasSubstr("quad.mtl: MTL line 2: map_Kd names no file"));
  cv::imwrite((dir / "leaf.png").string(), red_over_blue(false));
  write_text(dir / "quad.mtl", "newmtl leaf\nmap_Kd leaf.png\nbump -bm 2 missing bump.png\n");
  EXPECT_THAT(error(), HasSubstr("bump 'missing bump.png'"));
  write_text(dir / "quad.mtl", "newmtl leaf\nmap_Kd leaf.png\n");
  EXPECT_EQ(error(), "");
}

TEST(Textured, GltfWithADataBufferAndAnExternalPngWithAlpha) {
  const fs::path dir = temp_dir("gltf");
  cv::imwrite((dir / "leaf.png").string(), red_over_blue(true));
  const nlohmann::json buffer = {{"byteLength", 92}, {"uri", "data:application/octet-stream;base64," + base64(quad_buffer())}};
  const auto write = [&](const nlohmann::json& alpha) {
    write_text(dir / "quad.gltf", quad_gltf(buffer, {{"uri", "leaf.png"}}, alpha).dump());
    return load_mesh(dir / "quad.gltf");
  };
  const Mesh masked = write({{"alphaMode", "MASK"}, {"alphaCutoff", 0.25}});
  expect_top_on_red(masked);
  const auto& material = masked.materials[0];
  EXPECT_TRUE(material.base_colour->has_transparency);
  EXPECT_TRUE(material.alpha_test);
  EXPECT_FLOAT_EQ(material.alpha_cutoff, 0.25f);
  EXPECT_EQ(material.base_colour->rgba[3], 0);
  for (const auto& c : masked.colours) EXPECT_EQ(c, Eigen::Vector3f::Ones());  // glTF's base colour factor: 1
  EXPECT_FALSE(write({}).materials[0].alpha_test) << "OPAQUE (glTF's default) ignores the alpha";
  const Mesh blended = write({{"alphaMode", "BLEND"}});
  EXPECT_TRUE(blended.materials[0].alpha_test);
  EXPECT_FLOAT_EQ(blended.materials[0].alpha_cutoff, 0.5f);
  // glTF's colours are linear: a factor of 0.214 is sRGB's 0.5.
  nlohmann::json factor = quad_gltf(buffer, {{"uri", "leaf.png"}}, {});
  factor["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] = {0.2140411, 0.2140411, 0.2140411, 1.0};
  write_text(dir / "quad.gltf", factor.dump());
  for (const auto& c : load_mesh(dir / "quad.gltf").colours) EXPECT_NEAR(c.x(), 0.5f, 1e-4f);
}

TEST(Textured, UpAxisYAndOffset) {
  const fs::path dir = temp_dir("gltf_up");
  cv::imwrite((dir / "leaf.png").string(), red_over_blue(false));
  const nlohmann::json buffer = {{"byteLength", 92}, {"uri", "data:application/octet-stream;base64," + base64(quad_buffer())}};
  write_text(dir / "quad.gltf", quad_gltf(buffer, {{"uri", "leaf.png"}}, {}).dump());
  LoadOptions options;
  options.up = UpAxis::kY;
  options.scale = 2.0f;
  options.offset = Eigen::Vector3f(0, 0, 0.5f);
  const Mesh m = load_mesh(dir / "quad.gltf", options);
  // The file's +y is up: (x, y, z) -> (x, -z, y), scaled, then offset.
  EXPECT_TRUE(m.bounds().min().isApprox(Eigen::Vector3f(0, 0, 0.5f)));
  EXPECT_TRUE(m.bounds().max().isApprox(Eigen::Vector3f(2, 0, 2.5f)));
  for (const auto& n : m.normals) EXPECT_TRUE(n.isApprox(Eigen::Vector3f(0, -1, 0), 1e-5f)) << n.transpose();
  Eigen::Matrix3f to_mesh;
  to_mesh << 2, 0, 0, 0, 0, -2, 0, 2, 0;
  LoadOptions no_offset = options;
  no_offset.offset.setZero();
  expect_top_on_red(load_mesh(dir / "quad.gltf", no_offset), to_mesh);
}

TEST(Textured, GlbWithAnEmbeddedPngSharedByTwoMaterials) {
  const fs::path dir = temp_dir("glb");
  const std::string png = png_bytes(red_over_blue(false));
  const std::string bin = quad_buffer() + png;
  nlohmann::json document = quad_gltf({{"byteLength", bin.size()}}, {{"bufferView", 3}, {"mimeType", "image/png"}}, {});
  document["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 92}, {"byteLength", png.size()}});
  // A second node with the same mesh under another material using the same image.
  document["materials"].push_back(document["materials"][0]);
  document["materials"][1]["name"] = "leaf 2";
  document["meshes"].push_back(document["meshes"][0]);
  document["meshes"][1]["primitives"][0]["material"] = 1;
  document["nodes"].push_back({{"mesh", 1}, {"translation", {5, 0, 0}}});
  document["scenes"][0]["nodes"].push_back(1);
  write_text(dir / "quad.glb", glb(document, bin));
  const Mesh m = load_mesh(dir / "quad.glb");
  expect_top_on_red(m);
  ASSERT_EQ(m.materials.size(), 2u);
  ASSERT_EQ(m.parts.size(), 2u);
  EXPECT_EQ(m.materials[0].base_colour, m.materials[1].base_colour) << "one Texture per image";
  EXPECT_THAT(m.materials[0].base_colour->source, HasSubstr("quad.glb#image 0"));
}

TEST(Textured, FilesAGltfNamesAreChecked) {
  const fs::path dir = temp_dir("gltf_refs");
  const std::string data = "data:application/octet-stream;base64," + base64(quad_buffer());
  const auto error = [&](const nlohmann::json& buffer, const nlohmann::json& image) {
    write_text(dir / "quad.gltf", quad_gltf(buffer, image, {}).dump());
    return input_error_of([&] { load_mesh(dir / "quad.gltf"); });
  };
  const nlohmann::json good_buffer = {{"byteLength", 92}, {"uri", data}};
  EXPECT_THAT(error(good_buffer, {{"uri", "leaf.png"}}),
              HasSubstr("quad.gltf: image 'leaf.png': " + (dir / "leaf.png").string() + ": no such file"));
  write_text(dir / "leaf.png", "text");
  EXPECT_THAT(error(good_buffer, {{"uri", "leaf.png"}}), HasSubstr("image 'leaf.png': " + (dir / "leaf.png").string() + ": not a PNG or JPEG image"));
  cv::imwrite((dir / "leaf.png").string(), red_over_blue(false));
  EXPECT_EQ(error(good_buffer, {{"uri", "leaf.png"}}), "");
  EXPECT_THAT(error({{"byteLength", 93}, {"uri", data}}, {{"uri", "leaf.png"}}),
              HasSubstr("quad.gltf: buffers[0]: the data: URI holds fewer bytes than its byteLength"));
  EXPECT_THAT(error({{"byteLength", 92}, {"uri", "quad.bin"}}, {{"uri", "leaf.png"}}),
              HasSubstr("buffer 'quad.bin': " + (dir / "quad.bin").string() + ": no such file"));
  EXPECT_THAT(error({{"byteLength", 92}, {"uri", "https://example.com/quad.bin"}}, {{"uri", "leaf.png"}}),
              HasSubstr("only data: URIs and relative file paths"));
  EXPECT_THAT(error({{"byteLength", 1e300}, {"uri", data}}, {{"uri", "leaf.png"}}),
              HasSubstr("buffers[0].byteLength must be a whole number >= 0"));
  EXPECT_THAT(error(good_buffer, {{"uri", "data:image/png;base64," + base64("GIF89a....")}}),
              HasSubstr("images[0]: the image is not PNG or JPEG"));
  write_text(dir / "quad.gltf", "{\"asset\": ");
  EXPECT_THAT(input_error_of([&] { load_mesh(dir / "quad.gltf"); }), HasSubstr("quad.gltf: not valid JSON"));
  // A .glb cut short.
  const std::string whole = glb(quad_gltf({{"byteLength", 92}}, {{"uri", "leaf.png"}}, {}), quad_buffer());
  write_text(dir / "quad.glb", whole);
  EXPECT_EQ(input_error_of([&] { load_mesh(dir / "quad.glb"); }), "");
  write_text(dir / "quad.glb", whole.substr(0, whole.size() - 10));
  EXPECT_THAT(input_error_of([&] { load_mesh(dir / "quad.glb"); }), HasSubstr("quad.glb: the file is shorter than its header's length"));
}

TEST(Testdata, CropcraftObjModelsLoadTextured) {
  if (!fs::exists(kCropcraft)) GTEST_SKIP() << "no test data at " << kCropcraft << ": skipping the textured OBJ models";
  struct Case {
    const char* obj;
    const char* image;
    int width, height;
    const char* material;
    Eigen::Vector3f colour;  // maize's MTL has Kd 0.8; polygonum's none: white
  };
  const Case cases[] = {{"maize/maize_medium.obj", "maize/maize_leaf.jpg", 400, 225, "leaf.113", Eigen::Vector3f::Constant(0.8f)},
                        {"polygonum/polygonum_01.obj", "polygonum/polygonum_leaf.jpg", 252, 280, "knotweed", Eigen::Vector3f::Ones()}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.obj);
    const Mesh m = load_mesh(kCropcraft / c.obj);
    ASSERT_TRUE(m.textured());
    EXPECT_EQ(m.uvs.size(), m.positions.size());
    ASSERT_EQ(m.parts.size(), 1u);
    EXPECT_EQ(m.parts[0].index_count, m.indices.size());
    const auto& material = m.materials.at(m.parts[0].material);
    EXPECT_EQ(material.name, c.material);
    EXPECT_EQ(material.base_colour->width, c.width);
    EXPECT_EQ(material.base_colour->height, c.height);
    EXPECT_EQ(material.base_colour->source, (kCropcraft / c.image).string());
    EXPECT_FALSE(material.alpha_test);  // JPEG: no alpha
    EXPECT_TRUE(m.colours[0].isApprox(c.colour));
  }
}

TEST(Testdata, CropcraftFolderWithoutItsMtlOrImageIsRefused) {
  if (!fs::exists(kCropcraft)) GTEST_SKIP() << "no test data at " << kCropcraft << ": skipping the textured OBJ models";
  const auto copy = [](const std::string& name) {
    const fs::path dir = temp_dir("cropcraft_" + name);
    fs::copy(kCropcraft / "maize", dir);
    return dir;
  };
  const fs::path no_mtl = copy("no_mtl");
  fs::remove(no_mtl / "maize_medium.mtl");
  EXPECT_THAT(input_error_of([&] { load_mesh(no_mtl / "maize_medium.obj"); }),
              HasSubstr("mtllib 'maize_medium.mtl': " + (no_mtl / "maize_medium.mtl").string() + ": no such file"));
  const fs::path no_jpg = copy("no_jpg");
  fs::remove(no_jpg / "maize_leaf.jpg");
  EXPECT_THAT(input_error_of([&] { load_mesh(no_jpg / "maize_medium.obj"); }),
              HasSubstr("map_Kd 'maize_leaf.jpg': " + (no_jpg / "maize_leaf.jpg").string() + ": no such file"));
  const fs::path text_jpg = copy("text_jpg");
  write_text(text_jpg / "maize_leaf.jpg", "not a picture\n");
  EXPECT_THAT(input_error_of([&] { load_mesh(text_jpg / "maize_medium.obj"); }),
              HasSubstr((text_jpg / "maize_leaf.jpg").string() + ": not a PNG or JPEG image"));
}

// The shipped models are PLY files without materials: they must load as they
// did before textures, bit for bit (-0 and +0 alike). The checksum is
// FNV-1a 64 of every position, normal and colour float and every index, the
// files in name order, as the loader gave them before materials were read
// (commit 'mesh: materials' parent). Recompute it when a shipped model changes.
TEST(Assets, ShippedPlyModelsLoadExactlyAsBeforeTextures) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(LAVENDER_SOURCE_DIR) / "assets/plants")) {
    if (e.path().extension() == ".ply") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::uint64_t hash = 1469598103934665603ull;
  const auto add = [&](const void* p, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) hash = (hash ^ static_cast<const std::uint8_t*>(p)[k]) * 1099511628211ull;
  };
  const auto add_floats = [&](const std::vector<Eigen::Vector3f>& vs) {
    for (const auto& v : vs) {
      for (int k = 0; k < 3; ++k) {
        const float f = v[k] + 0.0f;  // -0 as +0
        add(&f, sizeof f);
      }
    }
  };
  for (const auto& file : files) {
    const Mesh m = load_mesh(file);
    EXPECT_FALSE(m.textured());
    EXPECT_TRUE(m.uvs.empty() && m.parts.empty() && m.materials.empty()) << file;
    add_floats(m.positions);
    add_floats(m.normals);
    add_floats(m.colours);
    add(m.indices.data(), m.indices.size() * sizeof(std::uint32_t));
  }
  EXPECT_EQ(files.size(), 39u);
  EXPECT_EQ(hash, 0xc6f8ece98c58bc2cull);
}
