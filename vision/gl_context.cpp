#include "vision/gl_context.hpp"

#define GL_GLEXT_PROTOTYPES 1
// GL/osmesa.h first: it includes GL/gl.h, which GL/glext.h needs.
// clang-format off
#include <GL/osmesa.h>
#include <GL/glext.h>
// clang-format on

#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace valvesim {

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;
};

GlContext::GlContext(int width_px, int height_px, int render_threads)
    : impl_(std::make_unique<Impl>()), width_(width_px), height_(height_px) {
  if (width_px <= 0 || height_px <= 0) throw std::runtime_error("GL context: bad image size");
  // llvmpipe (not softpipe, ~20x slower) with a pinned thread count.
  ::setenv("GALLIUM_DRIVER", "llvmpipe", 0);
  ::setenv("LP_NUM_THREADS", std::to_string(render_threads).c_str(), 1);
  // Attribute, value pairs.
  // clang-format off
  const int attribs[] = {OSMESA_FORMAT, OSMESA_BGRA, OSMESA_DEPTH_BITS, 24,
                         OSMESA_STENCIL_BITS, 0, OSMESA_ACCUM_BITS, 0,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  // clang-format on
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) {
    throw std::runtime_error(
        "cannot create an OSMesa OpenGL 3.3 core context (is Mesa's "
        "llvmpipe available?)");
  }
  impl_->buffer.assign(static_cast<std::size_t>(width_px) * height_px * 4, 0);
  MakeCurrent();
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer = top of the image
}

GlContext::~GlContext() {
  if (impl_ && impl_->context) OSMesaDestroyContext(impl_->context);
}

void GlContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
}

const std::uint8_t* GlContext::pixels() const { return impl_->buffer.data(); }

std::string GlContext::renderer_name() const {
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s ? s : "";
}

namespace {

GLuint CompileShader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(std::string("GLSL compile error: ") + log);
  }
  return shader;
}

}  // namespace

unsigned CompileGlProgram(const char* vertex_source, const char* fragment_source) {
  const GLuint vs = CompileShader(GL_VERTEX_SHADER, vertex_source);
  const GLuint fs = CompileShader(GL_FRAGMENT_SHADER, fragment_source);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    glDeleteProgram(program);
    throw std::runtime_error(std::string("GLSL link error: ") + log);
  }
  return program;
}

}  // namespace valvesim
