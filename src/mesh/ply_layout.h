// A PLY file's layout checked before assimp reads it. Assimp 5.2's PLY
// importer trusts the header: a repeated element, a list where a scalar was
// declared, a body shorter than its counts or a face index past the vertices
// make it read or free memory it does not own (found by tests/fuzz/). This
// walks the header and every element of the body once, without allocating
// per element, and rejects what the importer cannot take.
#pragma once

#include <string>
#include <string_view>

namespace lavender::mesh {

// Throws InputError "<name>: PLY: <what is wrong>" unless `bytes` is a PLY
// file with one vertex element (x, y and z among its scalar properties), at
// most one face element after it (one list of vertex indices, each naming a
// vertex, plus scalars), no other element, and a body that holds every
// element the header counts (ascii: one line each).
void check_ply_layout(std::string_view bytes, const std::string& name);

}  // namespace lavender::mesh
