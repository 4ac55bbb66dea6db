// The GL helpers (gl.h). Threading: the caller's context must be current.
#include "gl.h"

#include <stdexcept>
#include <string>

namespace lavender::render {

namespace {

// Throws with the info log when a shader or program failed its step.
void check_status(GLuint object, GLenum status, void (*get_iv)(GLuint, GLenum, GLint*),
                  void (*get_log)(GLuint, GLsizei, GLsizei*, GLchar*), void (*destroy)(GLuint),
                  const std::string& what) {
  GLint ok = 0;
  get_iv(object, status, &ok);
  if (ok) return;
  char log[4096] = {};
  get_log(object, sizeof log, nullptr, log);
  destroy(object);
  throw std::runtime_error("renderer: " + what + ": " + log);
}

GLuint compile(GLenum type, ShaderPieces pieces, const char* name) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, static_cast<GLsizei>(pieces.size()), pieces.begin(), nullptr);
  glCompileShader(shader);
  check_status(shader, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, glDeleteShader,
               std::string("shader ") + name + " does not compile");
  return shader;
}

}  // namespace

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw std::runtime_error(std::string("OpenGL error ") + std::to_string(e) + " in " + where);
}

GLuint link_program(ShaderPieces vertex, ShaderPieces fragment, const char* name) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex, name);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, name);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  check_status(program, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, glDeleteProgram,
               std::string("program ") + name + " does not link");
  return program;
}

void IndexedBuffers::release() {
  glDeleteVertexArrays(1, &vao);
  glDeleteBuffers(1, &vbo);
  glDeleteBuffers(1, &ibo);
  vao = vbo = ibo = 0;
}

IndexedBuffers upload_indexed(const Geometry& geometry, bool instanced) {
  IndexedBuffers b;
  glGenVertexArrays(1, &b.vao);
  glGenBuffers(1, &b.vbo);
  glGenBuffers(1, &b.ibo);
  glBindVertexArray(b.vao);
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(geometry.vertices.size() * sizeof(Vertex)),
               geometry.vertices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  glEnableVertexAttribArray(2);
  glEnableVertexAttribArray(6);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, position)));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, colour)));
  glVertexAttribPointer(6, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, uv)));
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(geometry.indices.size() * sizeof(std::uint32_t)),
               geometry.indices.data(), GL_STATIC_DRAW);
  if (instanced) {
    for (GLuint a = 3; a <= 5; ++a) {
      glEnableVertexAttribArray(a);
      glVertexAttribDivisor(a, 1);
    }
  }
  glBindVertexArray(0);
  b.indices = static_cast<GLsizei>(geometry.indices.size());
  return b;
}

void point_instances(GLuint instance_vbo, std::size_t first) {
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  const std::size_t base = first * sizeof(InstanceData);
  glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, sizeof(InstanceData),
                        reinterpret_cast<void*>(base + offsetof(InstanceData, position_scale)));
  glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, sizeof(InstanceData),
                        reinterpret_cast<void*>(base + offsetof(InstanceData, cos_sin)));
  glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, sizeof(InstanceData),
                        reinterpret_cast<void*>(base + offsetof(InstanceData, tint)));
}

void identity_placement() {
  glVertexAttrib4f(3, 0, 0, 0, 1);
  glVertexAttrib4f(4, 1, 0, 0, 0);
  glVertexAttrib4f(5, 1, 1, 1, 1);
}

}  // namespace lavender::render
