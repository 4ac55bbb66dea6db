// The files a glTF model names, as load_mesh reads them before assimp
// (src/mesh/gltf_refs.h): an input that starts with "glTF" as a .glb, any
// other as a .gltf's JSON. A file read must have a name.
#include "fuzz_input.h"
#include "gltf_refs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  const auto input = fuzz::bytes(data, size);
  fuzz::expect_only_input_errors([&] {
    for (const auto& file : mesh::read_gltf_refs(input, input.starts_with("glTF"), "fuzz.gltf")) {
      if (file.uri.empty()) fuzz::finding("a referenced file without a name");
    }
  });
  return 0;
}
