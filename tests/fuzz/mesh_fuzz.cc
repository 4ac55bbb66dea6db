// Mesh files through mesh::load_mesh (assimp), as the renderer loads plant
// and robot meshes. An input that starts with "ply" is read as a .ply file,
// any other as an .obj file (assimp picks its importer by the extension;
// one read per input, since assimp's OBJ importer zeroes a 16 MB buffer
// per file, which dominates the run time under ASan). A mesh that loads
// must be usable: as many normals and colours as positions, every index a
// vertex.
#include "fuzz_input.h"
#include "lavender/mesh/mesh.h"

namespace {

void check_usable(const lavender::mesh::Mesh& m) {
  using lavender::fuzz::finding;
  if (m.normals.size() != m.positions.size() || m.colours.size() != m.positions.size()) {
    finding(m.source + ": normals or colours do not match the positions");
  }
  if (m.indices.size() % 3 != 0) finding(m.source + ": indices are not whole triangles");
  for (const std::uint32_t i : m.indices) {
    if (i >= m.positions.size()) finding(m.source + ": index " + std::to_string(i) + " past the vertices");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace lavender;
  const auto input = fuzz::bytes(data, size);
  const auto file = fuzz::write_input(fuzz::fresh_folder(), input.starts_with("ply") ? "mesh.ply" : "mesh.obj", input);
  fuzz::expect_only_input_errors([&] { check_usable(mesh::load_mesh(file)); });
  return 0;
}
