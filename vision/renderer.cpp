#include "vision/renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
// GL/osmesa.h first: it includes GL/gl.h, which GL/glext.h needs.
// clang-format off
#include <GL/osmesa.h>
#include <GL/glext.h>
// clang-format on

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "vision/gl_context.hpp"
#include "vision/gl_conversions.hpp"
#include "vision/scene_geometry.hpp"

namespace valvesim {
namespace {

// Positions and normals arrive in the body's frame and are moved to the camera frame C
// (OpenCV axes) by u_X_CM; u_proj = GlProjection * X_GlEye_C takes C to clip space.
//
// Underwater light: ambient light from above plus a lamp at the camera, both attenuated along
// the path, then mixed towards the water colour with distance: colour = albedo * gain + water
// * (1 - t). It is evaluated per vertex (meshes are split finely enough for it to be smooth),
// which leaves the fragment one multiply-add (with the nearest-mip sampling below, a 640x480
// frame filled with the panel renders on llvmpipe in 4.7 ms instead of 6.9). The seabed, one
// large plane seen at grazing angles, keeps it per pixel (a small part of the usual views).
constexpr const char* kLight = R"(
uniform vec3 u_water;
uniform vec3 u_up_C;
uniform float u_attenuation;
uniform float u_ambient;
uniform float u_lamp;
uniform float u_cos_cone;
// gain: what multiplies the albedo; t: the fraction of the light that is not water.
void Light(vec3 p_C, vec3 n_C, out float gain, out float t) {
  float d = length(p_C);
  vec3 v = p_C / d;
  vec3 n = faceforward(normalize(n_C), v, normalize(n_C));
  float lambert = max(dot(n, -v), 0.0);
  float spot = smoothstep(u_cos_cone - 0.15, u_cos_cone + 0.05, v.z);
  float sky = 0.55 + 0.45 * dot(n, u_up_C);
  t = exp(-u_attenuation * d);
  gain = t * (u_ambient * sky + u_lamp * lambert * spot * t / (1.0 + 0.15 * d * d));
}
)";

constexpr const char* kVertexInputs = R"(
layout(location = 0) in vec3 a_p;
layout(location = 1) in vec3 a_n;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_X_CM;
uniform mat4 u_proj;
uniform vec2 u_uv_scale;
)";

// Lit per vertex: the fragment gets the water's share of the colour and the gain on the
// albedo (plain materials: the whole colour), and as few varyings as possible (llvmpipe
// interpolates each component at every pixel).
constexpr const char* kLitVertexMain = R"(
uniform vec3 u_albedo;
out vec4 v_fog_gain;
out vec2 v_uv;
void main() {
  vec4 p = u_X_CM * vec4(a_p, 1.0);
  float gain, t;
  Light(p.xyz, mat3(u_X_CM) * a_n, gain, t);
  v_fog_gain = vec4(u_water * (1.0 - t) + u_albedo * gain, gain);
  v_uv = a_uv * u_uv_scale;
  gl_Position = u_proj * p;
}
)";

constexpr const char* kPlainFragment = R"(#version 330 core
in vec4 v_fog_gain;
out vec4 frag;
void main() { frag = vec4(v_fog_gain.rgb, 1.0); }
)";

// Textured: u_albedo is black, so v_fog_gain.rgb is the water's share alone.
constexpr const char* kTexturedFragment = R"(#version 330 core
in vec4 v_fog_gain;
in vec2 v_uv;
uniform sampler2D u_texture;
out vec4 frag;
void main() { frag = vec4(texture(u_texture, v_uv).rgb * v_fog_gain.a + v_fog_gain.rgb, 1.0); }
)";

// Lit per pixel (the seabed).
constexpr const char* kPixelVertexMain = R"(
out vec3 v_p_C;
out vec3 v_n_C;
out vec2 v_uv;
void main() {
  vec4 p = u_X_CM * vec4(a_p, 1.0);
  v_p_C = p.xyz;
  v_n_C = mat3(u_X_CM) * a_n;
  v_uv = a_uv * u_uv_scale;
  gl_Position = u_proj * p;
}
)";

constexpr const char* kPixelFragmentMain = R"(
in vec3 v_p_C;
in vec3 v_n_C;
in vec2 v_uv;
uniform sampler2D u_texture;
out vec4 frag;
void main() {
  float gain, t;
  Light(v_p_C, v_n_C, gain, t);
  frag = vec4(texture(u_texture, v_uv).rgb * gain + u_water * (1.0 - t), 1.0);
}
)";

struct Program {
  GLuint id = 0;
  GLint X_CM, proj, uv_scale, water, up_C, attenuation, ambient, lamp, cos_cone, albedo, texture;
};

Program MakeProgram(const std::string& vertex_source, const std::string& fragment_source) {
  Program p;
  p.id = CompileGlProgram(vertex_source.c_str(), fragment_source.c_str());
  auto loc = [&](const char* name) { return glGetUniformLocation(p.id, name); };
  p.X_CM = loc("u_X_CM");
  p.proj = loc("u_proj");
  p.uv_scale = loc("u_uv_scale");
  p.water = loc("u_water");
  p.up_C = loc("u_up_C");
  p.attenuation = loc("u_attenuation");
  p.ambient = loc("u_ambient");
  p.lamp = loc("u_lamp");
  p.cos_cone = loc("u_cos_cone");
  p.albedo = loc("u_albedo");
  p.texture = loc("u_texture");
  return p;
}

constexpr const char* kVersion = "#version 330 core\n";

Program LitPerVertex(const char* fragment_source) {
  return MakeProgram(std::string(kVersion) + kVertexInputs + kLight + kLitVertexMain,
                     fragment_source);
}

Program LitPerPixel() {
  return MakeProgram(std::string(kVersion) + kVertexInputs + kPixelVertexMain,
                     std::string(kVersion) + kLight + kPixelFragmentMain);
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
};

GpuMesh Upload(const Mesh& mesh) {
  GpuMesh g;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(MeshVertex)),
               mesh.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &g.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  const auto stride = static_cast<GLsizei>(sizeof(MeshVertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(MeshVertex, p_M)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(MeshVertex, n_M)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(MeshVertex, uv)));
  glBindVertexArray(0);
  g.count = static_cast<GLsizei>(mesh.indices.size());
  return g;
}

GLuint UploadTexture(const cv::Mat& bgr, bool repeat) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::runtime_error("texture must be BGR 8UC3");
  const cv::Mat img = bgr.isContinuous() ? bgr : bgr.clone();
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.cols, img.rows, 0, GL_BGR, GL_UNSIGNED_BYTE,
               img.data);
  glGenerateMipmap(GL_TEXTURE_2D);
  // The nearest mip level, bilinear within it: a third cheaper than trilinear on llvmpipe.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  const GLint wrap = repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  return tex;
}

cv::Mat ReadTexture(const std::string& file) {
  cv::Mat img = cv::imread(file, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error("cannot read the panel texture " + file);
  return img;
}

// Front to back for the usual views (arm and jaws, valves, face, panel body, hull, seabed), so
// that llvmpipe's early depth test skips shading most hidden fragments.
int DrawRank(const SceneObject& o) {
  switch (o.anchor) {
    case Anchor::kArmLink:
    case Anchor::kJaw:
      return 0;
    case Anchor::kValve:
      return 1;
    case Anchor::kPanel:
      return o.material == Material::kPanelTexture ? 2 : 3;
    case Anchor::kBody:
      return 4;
    case Anchor::kWorld:
      return 5;
  }
  return 6;
}

void SetMatrix(GLint loc, const Eigen::Matrix4f& m) {
  glUniformMatrix4fv(loc, 1, GL_FALSE, m.data());
}

}  // namespace

struct Renderer::Impl {
  Scenario scenario;
  GlContext context;
  Program plain;
  Program textured;
  Program seabed;
  std::vector<SceneObject> objects;
  std::vector<GpuMesh> meshes;
  std::vector<std::size_t> draw_order;  // indices into objects, nearest first
  GLuint panel_texture = 0;
  GLuint seabed_texture = 0;
  Eigen::Matrix4f proj;
  AnchorPoses poses;
  cv::Mat image;  // BGR
  cv::Mat bgra;   // a header over the context's pixels

  Impl(const Scenario& s, const cv::Mat& panel_bgr)
      : scenario(s), context(s.camera.width_px, s.camera.height_px, s.vision.render_threads) {
    plain = LitPerVertex(kPlainFragment);
    textured = LitPerVertex(kTexturedFragment);
    seabed = LitPerPixel();
    objects = BuildSceneObjects(s);
    for (const SceneObject& o : objects) meshes.push_back(Upload(o.mesh));
    for (std::size_t i = 0; i < objects.size(); ++i) draw_order.push_back(i);
    std::stable_sort(draw_order.begin(), draw_order.end(), [&](std::size_t a, std::size_t b) {
      return DrawRank(objects[a]) < DrawRank(objects[b]);
    });
    panel_texture = UploadTexture(panel_bgr, false);
    seabed_texture = UploadTexture(GenerateSeabedTexture(512), true);
    proj = GlProjection(s.camera) * GlView(Pose3::Identity());
    image.create(s.camera.height_px, s.camera.width_px, CV_8UC3);
  }

  void SetCommon(const Program& p, const Pose3& X_WC) {
    const CameraParams& c = scenario.camera;
    glUseProgram(p.id);
    SetMatrix(p.proj, proj);
    glUniform3f(p.water, float(c.water_rgb.x()), float(c.water_rgb.y()), float(c.water_rgb.z()));
    const Vec3 up_C = X_WC.linear().transpose() * Vec3(0, 0, -1);  // W is NED: up is -z_W
    glUniform3f(p.up_C, float(up_C.x()), float(up_C.y()), float(up_C.z()));
    glUniform1f(p.attenuation, float(c.attenuation_per_m));
    glUniform1f(p.ambient, float(c.ambient));
    glUniform1f(p.lamp, float(c.lamp_intensity));
    glUniform1f(p.cos_cone, float(std::cos(DegToRad(c.lamp_cone_deg))));
  }

  // scissor: the whole buffer is cleared (llvmpipe's fast clear), then only the scissor box
  // drawn.
  void Draw(const SceneState& scene, bool scissor = false) {
    const Pose3 X_WC = scene.X_WB * scenario.camera.X_BC();
    const Pose3 X_CW = X_WC.inverse();
    ComputeAnchorPoses(scenario, scene, &poses);
    const Vec3& w = scenario.camera.water_rgb;
    glViewport(0, 0, scenario.camera.width_px, scenario.camera.height_px);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glEnable(GL_CULL_FACE);  // closed meshes: their back faces are hidden anyway
    glClearColor(float(w.x()), float(w.y()), float(w.z()), 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (scissor) glEnable(GL_SCISSOR_TEST);
    // One program per material kind (a uniform branch around texture() makes llvmpipe
    // sample every pixel), switched only where the front-to-back order changes material.
    const Program* current = nullptr;
    for (const std::size_t i : draw_order) {
      const SceneObject& o = objects[i];
      const Program* p = o.material == Material::kPlain          ? &plain
                         : o.material == Material::kPanelTexture ? &textured
                                                                 : &seabed;
      if (p != current) SetCommon(*p, X_WC);
      current = p;
      SetMatrix(p->X_CM, GlModel(X_CW * ObjectPose_W(o, poses, kJawThickness_m)));
      glUniform2f(p->uv_scale, float(o.uv_scale.x()), float(o.uv_scale.y()));
      const Vec3 albedo = p == &plain ? o.rgb : Vec3::Zero();  // textured: see kTexturedFragment
      glUniform3f(p->albedo, float(albedo.x()), float(albedo.y()), float(albedo.z()));
      if (p != &plain) {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D,
                      o.material == Material::kPanelTexture ? panel_texture : seabed_texture);
        glUniform1i(p->texture, 0);
      }
      glBindVertexArray(meshes[i].vao);
      glDrawElements(GL_TRIANGLES, meshes[i].count, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
    glDisable(GL_SCISSOR_TEST);
    glFinish();
  }
};

Renderer::Renderer(const Scenario& scenario)
    : Renderer(scenario, ReadTexture(scenario.panel.template_image)) {}

Renderer::Renderer(const Scenario& scenario, const cv::Mat& panel_texture_bgr)
    : impl_(std::make_unique<Impl>(scenario, panel_texture_bgr)) {}

Renderer::~Renderer() = default;

const cv::Mat& Renderer::RenderBgra(const SceneState& scene) {
  impl_->context.MakeCurrent();
  glDisable(GL_SCISSOR_TEST);
  impl_->Draw(scene);
  impl_->bgra = cv::Mat(impl_->context.height(), impl_->context.width(), CV_8UC4,
                        const_cast<std::uint8_t*>(impl_->context.pixels()));
  return impl_->bgra;
}

const cv::Mat& Renderer::RenderBgra(const SceneState& scene, const cv::Rect& region) {
  const int width = impl_->context.width(), height = impl_->context.height();
  const cv::Rect r = region & cv::Rect(0, 0, width, height);
  impl_->context.MakeCurrent();
  // GL's window y runs up from the bottom row; the buffer's row 0 is the top (OSMESA_Y_UP 0).
  glScissor(r.x, height - r.y - r.height, r.width, r.height);
  impl_->Draw(scene, /*scissor=*/true);
  impl_->bgra = cv::Mat(height, width, CV_8UC4, const_cast<std::uint8_t*>(impl_->context.pixels()));
  return impl_->bgra;
}

const cv::Mat& Renderer::Render(const SceneState& scene) {
  cv::cvtColor(RenderBgra(scene), impl_->image, cv::COLOR_BGRA2BGR);
  return impl_->image;
}

Pose3 Renderer::X_WC(const SceneState& scene) const {
  return scene.X_WB * impl_->scenario.camera.X_BC();
}

std::string Renderer::gl_renderer() const {
  impl_->context.MakeCurrent();
  return impl_->context.renderer_name();
}

}  // namespace valvesim
