// Fewer triangles for a coarser level of detail (meshoptimizer).
// Threading: reentrant; deterministic (the same mesh gives the same result).
#pragma once

#include <cstddef>

#include "lavender/mesh/mesh.h"

namespace lavender::mesh {

// The mesh with at most `max_triangles` triangles. Each part is simplified
// by edge collapses as far as `max_error_m` (metres: how far the next
// collapse would move the surface) allows, but never below its share of a
// quarter of the budget: thin blades and leaves fold into lines within any
// error bound, the error being a distance blind to the area lost. Where
// that leaves more than `max_triangles` (collapses
// blocked by the error or the topology), the parts are simplified again
// without the error bound, then by vertex clustering (meshopt's "sloppy"
// simplifier), which reaches any budget. Parts, materials, uvs, colours and
// normals are kept (vertices are not moved, only dropped); unused vertices
// are dropped, the others kept in the order of their first use. An empty
// part is dropped.
Mesh simplify(const Mesh& mesh, std::size_t max_triangles, float max_error_m);

}  // namespace lavender::mesh
