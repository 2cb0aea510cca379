#pragma once
// An off-screen OpenGL 3.3 core context (OSMesa, llvmpipe: no display, no GPU) rendering into
// a BGRA buffer whose first row is the top of the image, plus shader helpers. One context per
// Renderer, created once per run. llvmpipe's thread count is read from LP_NUM_THREADS when the
// first context of the process is created; the constructor sets it (pixels do not depend on
// it, only speed). Not thread-safe: use a context from one thread.
#include <cstdint>
#include <memory>
#include <string>

namespace valvesim {

class GlContext {
 public:
  /// Throws std::runtime_error if no context can be created (the message says why).
  GlContext(int width_px, int height_px, int render_threads);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Binds this context and its buffer to the calling thread (cheap; done before each frame).
  void MakeCurrent();
  /// The colour buffer, BGRA 8-bit, width x height, row 0 at the top. Valid after glFinish().
  const std::uint8_t* pixels() const;
  int width() const { return width_; }
  int height() const { return height_; }
  /// GL_RENDERER string, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_;
  int height_;
};

/// Compiles and links a GLSL program; throws std::runtime_error with the info log on failure.
/// Requires a current context. Returns the GL program name.
unsigned CompileGlProgram(const char* vertex_source, const char* fragment_source);

}  // namespace valvesim
