// View: its framebuffer, shadow map and instance buffer (the passes that
// draw into them are in renderer.cc). Threading: as view.h says.
#include "lavender/render/view.h"

#include <stdexcept>
#include <string>

#include "gl_objects.h"

namespace lavender::render {

ViewGpu::ViewGpu() { glGenBuffers(1, &instance_vbo); }

ViewGpu::~ViewGpu() {
  glDeleteBuffers(1, &instance_vbo);
  glDeleteFramebuffers(1, &fbo);
  glDeleteRenderbuffers(1, &colour_rb);
  glDeleteRenderbuffers(1, &label_rb);
  glDeleteRenderbuffers(1, &depth_rb);
  glDeleteFramebuffers(1, &shadow_fbo);
  glDeleteTextures(1, &shadow_tex);
}

void ViewGpu::ensure_framebuffer(int w, int h) {
  if (fbo != 0 && w == width && h == height) return;
  if (fbo == 0) {
    glGenFramebuffers(1, &fbo);
    glGenRenderbuffers(1, &colour_rb);
    glGenRenderbuffers(1, &label_rb);
    glGenRenderbuffers(1, &depth_rb);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, colour_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, label_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_R8UI, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
  // 32-bit float depth: the depth image is decoded from it (1 mm over 10 m).
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, label_rb);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("renderer: framebuffer " + std::to_string(w) + " x " + std::to_string(h) +
                             " incomplete (status " + std::to_string(status) + ")");
  }
  width = w;
  height = h;
  rgba.resize(std::size_t(w) * h * 4);
  labels.resize(std::size_t(w) * h);
  depth.resize(std::size_t(w) * h);
}

void ViewGpu::ensure_shadow_map(int px) {
  if (shadow_fbo != 0) return;
  glGenTextures(1, &shadow_tex);
  glBindTexture(GL_TEXTURE_2D, shadow_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, px, px, 0, GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
  // Linear filtering of a comparison sampler gives 2 x 2 percentage-closer
  // filtering for free: softer, less aliased shadow edges.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("renderer: shadow framebuffer incomplete");
  }
}

View::View(const Scene& scene) : scene_(scene) {
  scene_.context().make_current();
  gpu_ = std::make_unique<ViewGpu>();
}

View::~View() {
  // GL objects belong to the context: make it current before deleting them.
  scene_.context().make_current();
  gpu_.reset();
}

}  // namespace lavender::render
