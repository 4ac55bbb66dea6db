// A plant model the tests write themselves, as another project's files
// would come: glTF 2.0 (y up, metres), its geometry in a data: URI buffer
// and its leaf texture in a PNG beside it, with cut-out leaves (alphaMode
// MASK). A stem and `leaves` quads around it, each a leaf-shaped cut-out of
// a green texture with a lighter midrib.
#pragma once

#include <filesystem>
#include <string>

namespace lavender::testing {

struct GltfPlant {
  int leaves = 8;
  double height_m = 0.5;   // top of the highest leaf
  double leaf_length_m = 0.25;
  bool glb = false;        // one .glb file, the PNG in its BIN chunk, instead of .gltf + PNG
};

// Writes `dir`/`name`.gltf and `dir`/`name`_leaf.png (or `dir`/`name`.glb)
// and returns the model file.
std::filesystem::path write_gltf_plant(const std::filesystem::path& dir, const std::string& name,
                                       const GltfPlant& plant = {});

}  // namespace lavender::testing
