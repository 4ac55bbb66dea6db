// An OBJ file's face, line and point indices checked before assimp reads
// it. Assimp 5.2's OBJ importer finds an index past the vertices, texture
// coordinates or normals itself, but leaks the mesh it was building when it
// throws (found by tests/fuzz/); this rejects such a file first.
#pragma once

#include <string>
#include <string_view>

namespace lavender::mesh {

// Throws InputError "<name>: OBJ line <n>: <what is wrong>" when an index of
// an `f`, `l` or `p` element (a line starting with that letter, as assimp
// reads it) is 0, names a vertex, texture coordinate or normal that the file
// does not have, or (negative) counts back past the first one declared so
// far; when a line element has fewer than two vertex indices, a line holds a
// NUL byte, or a vertex (texture coordinate) has other than 3, 4, 6 or 7 (2
// or 3) numbers as assimp counts them (assimp leaks on these too).
void check_obj_indices(std::string_view bytes, const std::string& name);

}  // namespace lavender::mesh
