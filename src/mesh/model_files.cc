#include "model_files.h"

#include <fstream>

#include "gltf_refs.h"
#include "lavender/common/error.h"
#include "lavender/io/files.h"
#include "texture.h"

namespace lavender::mesh {
namespace fs = std::filesystem;
namespace {

// Refuses `what` ("mtllib 'x.mtl'") of `model` unless `path` is a file of
// `min_size` bytes at least and, for an image, PNG or JPEG.
void check_named_file(const fs::path& model, const std::string& what, const fs::path& path, std::uintmax_t min_size,
                      bool image) {
  const auto fail = [&](const std::string& why) {
    throw InputError(model.string() + ": " + what + ": " + path.string() + ": " + why);
  };
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) fail(fs::exists(path, ec) ? "is not a file" : "no such file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail("cannot read (" + ec.message() + ")");
  if (size == 0) fail("the file is empty");
  if (size < min_size) fail("holds " + std::to_string(size) + " bytes, fewer than its byteLength " + std::to_string(min_size));
  if (!image) return;
  std::string head(8, '\0');
  std::ifstream in(path, std::ios::binary);
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  if (!is_png_or_jpeg(head)) fail("not a PNG or JPEG image");
}

}  // namespace

std::vector<MtlMaterial> check_obj_files(const fs::path& file, std::string_view obj, std::vector<fs::path>* named) {
  std::vector<MtlMaterial> materials;
  for (const std::string& library : read_obj_material_libraries(obj)) {
    const fs::path path = file.parent_path() / library;
    check_named_file(file, "mtllib '" + library + "'", path, 0, false);
    if (named != nullptr) named->push_back(path);
    const MtlRefs refs = read_mtl_refs(io::read_file(path, "material library"), path.string());
    for (const MtlImage& image : refs.images) {
      // Relative to the OBJ's folder, as load_mesh resolves the texture (assimp passes the name on as written).
      check_named_file(file, path.filename().string() + " line " + std::to_string(image.line) + ": " + image.keyword +
                                 " '" + image.file + "'",
                       file.parent_path() / image.file, 0, true);
      if (named != nullptr) named->push_back(file.parent_path() / image.file);
    }
    materials.insert(materials.end(), refs.materials.begin(), refs.materials.end());
  }
  return materials;
}

void check_gltf_files(const fs::path& file, std::string_view bytes, bool binary, std::vector<fs::path>* named) {
  for (const GltfFile& ref : read_gltf_refs(bytes, binary, file.string())) {
    check_named_file(file, std::string(ref.image ? "image" : "buffer") + " '" + ref.uri + "'",
                     file.parent_path() / ref.uri, ref.min_size, ref.image);
    if (named != nullptr) named->push_back(file.parent_path() / ref.uri);
  }
}

}  // namespace lavender::mesh
