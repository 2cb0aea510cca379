#pragma once
// What the forward camera sees, rendered off-screen with OSMesa (llvmpipe; no display, no
// GPU): the valve panel with its template texture and the T-bar handles at their current
// angles, the arm links and jaws (which occlude the panel when in front of it), the vehicle's
// hull, a support post and the seabed; underwater look from CameraParams (attenuation with
// distance towards the water colour, ambient light from above, a lamp at the camera).
//
// The projection comes from the camera intrinsics through vision/gl_conversions.hpp, so a
// point p_C in the camera frame appears at pixel (fx x/z + cx, fy y/z + cy) exactly, row 0 at
// the top. The camera is at X_WC = X_WB * X_BC. Deterministic: the same scene gives the same
// pixels (also across llvmpipe thread counts). One GL context per Renderer, made once.
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "core/scenario.hpp"
#include "core/scene.hpp"

namespace valvesim {

class Renderer {
 public:
  /// Geometry from scenario.panel/arm/camera; the face texture from panel.template_image.
  /// Throws std::runtime_error if the texture cannot be read or no GL context can be made.
  explicit Renderer(const Scenario& scenario);
  /// As above with the face texture given (BGR 8UC3, covering the face as in panel_template).
  Renderer(const Scenario& scenario, const cv::Mat& panel_texture_bgr);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the scene: BGR 8UC3, height_px x width_px. The reference stays valid (and is
  /// overwritten) until the next call. scene.valve_angle_rad may be shorter than the panel's
  /// valves: the missing ones use their initial angles.
  const cv::Mat& Render(const SceneState& scene);
  /// As Render, but the GL framebuffer itself, BGRA 8UC4 (no conversion; what vision needs
  /// when the frame is not degraded). Valid until the next Render or RenderBgra.
  const cv::Mat& RenderBgra(const SceneState& scene);
  /// As RenderBgra, but the scene is drawn only in `region` (image coordinates, clipped to the
  /// image), each pixel exactly as a full render draws it (a GL scissor: rasterisation does not
  /// change); outside it the frame is the water's clear colour. For vision that reads only the
  /// region (tracking on a prior).
  const cv::Mat& RenderBgra(const SceneState& scene, const cv::Rect& region);

  /// Camera pose in W for this scene.
  Pose3 X_WC(const SceneState& scene) const;
  /// The GL renderer in use, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace valvesim
