// The renderer's small OpenGL helpers: error checks, program linking, the
// upload of a triangle list into a vertex array, and the vertex attribute
// layout that the scene programs (shaders.h) read. Private to src/render/.
// Threading: GL calls; the caller's context must be current on this thread.
#pragma once

// epoxy's headers must come before any other GL or EGL header.
#include <epoxy/gl.h>

#include <cstddef>
#include <initializer_list>

#include "vertex.h"

namespace lavender::render {

// Throws std::runtime_error naming `where` when GL has recorded an error.
void check_gl(const char* where);

// A program from a vertex and a fragment shader, each compiled from its
// pieces as one text (shaders.h). Throws std::runtime_error with the info log.
using ShaderPieces = std::initializer_list<const char*>;
GLuint link_program(ShaderPieces vertex, ShaderPieces fragment, const char* name);

// A vertex array with its vertex and index buffers, filled once.
struct IndexedBuffers {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei indices = 0;
  void release();  // deletes what was made (0 names are ignored)
};
// Uploads `geometry` with the Vertex layout in attributes 0..2 and 6. With
// `instanced`, attributes 3..5 are enabled as per-instance arrays (pointed
// at the frame's instances by point_instances()); without, they stay off
// and read identity_placement()'s constants.
IndexedBuffers upload_indexed(const Geometry& geometry, bool instanced);

// Points the bound vertex array's instance attributes 3..5 at the instances
// from `first` on in `instance_vbo`. GL 3.3 has no base instance: each draw
// points at its slice of the frame's instance buffer instead.
void point_instances(GLuint instance_vbo, std::size_t first);

// For geometry already in the world (terrain, baked plants), drawn by the
// instanced scene programs with the instance attributes off: constants that
// make the placement the identity and the tint white.
void identity_placement();

}  // namespace lavender::render
