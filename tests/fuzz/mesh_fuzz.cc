// Mesh files through mesh::load_mesh (assimp), as the renderer loads plant
// and robot meshes. Every input is read both as a .ply and as an .obj file
// (assimp picks its importer by the extension). A mesh that loads must be
// usable: as many normals and colours as positions, every index a vertex.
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
  const auto& folder = fuzz::fresh_folder();
  for (const char* name : {"mesh.ply", "mesh.obj"}) {
    const auto file = fuzz::write_input(folder, name, fuzz::bytes(data, size));
    fuzz::expect_only_input_errors([&] { check_usable(mesh::load_mesh(file)); });
  }
  return 0;
}
