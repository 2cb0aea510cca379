// The render floor: what llvmpipe alone costs for a frame at the camera's size, so the loop's
// render can be judged against it on any machine (scripts/bench.sh prints the ratio). One
// quad covering the whole frame, textured with the panel's template (mipmapped and filtered as
// the renderer does), depth test on, through the same OSMesa context (one llvmpipe thread):
// clear, draw, glFinish. No scene, no lighting, no vision.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "core/scenario.hpp"
#include "vision/gl_context.hpp"

namespace valvesim {
namespace {

constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec2 a_xy;
out vec2 v_uv;
void main() { v_uv = 0.5 * a_xy + 0.5; gl_Position = vec4(a_xy, 0.5, 1.0); }
)";
constexpr const char* kFragment = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_texture;
out vec4 frag;
void main() { frag = vec4(texture(u_texture, v_uv).rgb, 1.0); }
)";

class RenderFloor {
 public:
  explicit RenderFloor(const Scenario& s)
      : context_(s.camera.width_px, s.camera.height_px, /*render_threads=*/1) {
    const std::filesystem::path file =
        std::filesystem::path(VALVESIM_SOURCE_DIR) / "assets" / "panel_template.png";
    const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (bgr.empty()) throw std::runtime_error("cannot read " + file.string());
    program_ = CompileGlProgram(kVertex, kFragment);
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, bgr.cols, bgr.rows, 0, GL_BGR, GL_UNSIGNED_BYTE,
                 bgr.data);
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    const float quad_xy[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    glGenVertexArrays(1, &vao_);
    glBindVertexArray(vao_);
    glGenBuffers(1, &vbo_);
    glBindBuffer(GL_ARRAY_BUFFER, vbo_);
    glBufferData(GL_ARRAY_BUFFER, sizeof quad_xy, quad_xy, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    glBindVertexArray(0);
  }

  void Frame() {
    context_.MakeCurrent();
    glViewport(0, 0, context_.width(), context_.height());
    glEnable(GL_DEPTH_TEST);
    glClearColor(0.1f, 0.3f, 0.4f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glUseProgram(program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glUniform1i(glGetUniformLocation(program_, "u_texture"), 0);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glBindVertexArray(0);
    glFinish();
  }
  const std::uint8_t* pixels() const { return context_.pixels(); }

 private:
  GlContext context_;
  GLuint program_ = 0;
  GLuint texture_ = 0;
  GLuint vao_ = 0;
  GLuint vbo_ = 0;
};

// Per frame at the camera's default size. Wall time: the rasteriser runs on llvmpipe's own
// thread, which the main thread's CPU time would leave out.
void BM_RenderFloorFrame(benchmark::State& state) {
  RenderFloor floor{Scenario()};
  for (int i = 0; i < 5; ++i) floor.Frame();
  for (auto _ : state) {
    floor.Frame();
    benchmark::DoNotOptimize(floor.pixels()[0]);
  }
}
BENCHMARK(BM_RenderFloorFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace valvesim

BENCHMARK_MAIN();
