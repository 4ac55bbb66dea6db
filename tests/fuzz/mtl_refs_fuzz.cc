// The files an OBJ model names, as load_mesh reads them before assimp
// (src/mesh/mtl_refs.h): the input as an MTL file and as an OBJ file's
// mtllib lines. A statement read must name a file: a non-empty name
// without a line break.
#include "fuzz_input.h"
#include "mtl_refs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  const auto input = fuzz::bytes(data, size);
  const auto usable = [](const std::string& file) { return !file.empty() && file.find('\n') == std::string::npos; };
  for (const std::string& library : mesh::read_obj_material_libraries(input)) {
    if (!usable(library)) fuzz::finding("mtllib '" + library + "' is no file name");
  }
  fuzz::expect_only_input_errors([&] {
    for (const auto& image : mesh::read_mtl_refs(input, "fuzz.mtl").images) {
      if (!usable(image.file) || image.line < 1) fuzz::finding(image.keyword + " '" + image.file + "' is no file name");
    }
  });
  return 0;
}
