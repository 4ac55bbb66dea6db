// The files a glTF model names, read before assimp sees it (assimp 5.2
// reports a missing image only as a warning, and the model loads untextured).
// Takes the file's bytes and never touches the file system
// (check_model_files does).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace lavender::mesh {

struct GltfFile {
  std::string uri;            // relative to the model's folder, as written (assimp 5.2 does not percent-decode)
  std::uint64_t min_size = 0;  // a buffer's byteLength
  bool image = false;          // must be PNG or JPEG
};

// Reads a .gltf file's JSON (`binary` false) or a .glb file's header and
// chunks (`binary` true): returns the external files of buffers[].uri and
// images[].uri, and checks what is embedded: a data: URI's decoded size
// against the buffer's byteLength, the glb's BIN chunk likewise, and an
// embedded image (data: URI, or a bufferView of an embedded buffer) by its
// first bytes: PNG or JPEG. Images in a bufferView of an external buffer are
// not looked at. Throws InputError "<name>: <what is wrong>" for anything
// malformed (not JSON, a truncated glb, a count that is not a whole number,
// an index or range out of bounds, a URI with a scheme other than data:).
std::vector<GltfFile> read_gltf_refs(std::string_view bytes, bool binary, const std::string& name);

}  // namespace lavender::mesh
