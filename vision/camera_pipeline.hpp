#pragma once
// The camera tick's hook for the loop (docs/architecture.md, loop stage 2), in two layers:
//   VisionPipeline  an image (any source: rendered, a photograph) -> panel pose + valve angles;
//   CameraPipeline  a SceneState -> rendered frame -> seeded blur/noise -> VisionPipeline.
// Both are built once per run (template features, GL context) and reuse their buffers.
// Timings: give a clock with SetClock (e.g. the loop's WallClock) and read timings(); vision
// never reads a clock itself and its results never depend on one.
// Determinism: cv::setNumThreads(vision.opencv_threads) is applied when a pipeline is built
// (process-wide); llvmpipe's threads are pinned by the renderer. Same inputs, same outputs.
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "core/arm_kinematics.hpp"
#include "core/detection.hpp"
#include "core/scenario.hpp"
#include "core/scene.hpp"
#include "vision/image_noise.hpp"
#include "vision/panel_detector.hpp"
#include "vision/renderer.hpp"
#include "vision/stage_timer.hpp"
#include "vision/valve_angle.hpp"

namespace valvesim {

class VisionPipeline {
 public:
  /// The valve panel: `template_bgr` is its face texture (vision/panel_template.hpp); the
  /// detection carries the valve angles. Throws std::invalid_argument if it is unusable.
  VisionPipeline(const CameraParams& camera, const PanelParams& panel, const VisionParams& vision,
                 const cv::Mat& template_bgr);
  /// Any planar object `template_bgr` shows, a face of `face_size_m` (width, height, m): the
  /// pose only, valve_angle_rad left empty (no valve layout is known). Throws as above.
  VisionPipeline(const CameraParams& camera, const Eigen::Vector2d& face_size_m,
                 const VisionParams& vision, const cv::Mat& template_bgr);

  /// `image`: BGR, BGRA or grey, camera.width_px x camera.height_px (throws std::invalid_argument
  /// otherwise). `prior_X_CP`: predicted panel pose for tracking (e.g. the EKF's), or nullopt.
  /// Returns the detection, with valve_angle_rad filled for the panel, or nullopt if it is not
  /// seen (detector().diagnostics() says why). `occluders`: the robot's own parts in front of
  /// the camera (ArmOccluders), whose valves are left unknown.
  /// `only_valve`: measure that valve's angle alone (the others left unknown).
  std::optional<PanelDetection> Analyze(const cv::Mat& image,
                                        const std::optional<Pose3>& prior_X_CP,
                                        StageTimer* timer = nullptr,
                                        const std::vector<Occluder>& occluders = {},
                                        std::optional<int> only_valve = std::nullopt);

  const PanelDetector& detector() const { return detector_; }
  bool measures_valves() const { return valves_.has_value(); }

 private:
  int opencv_threads_;  // pinned before the detector computes the template's features
  PanelDetector detector_;
  std::optional<ValveAngleEstimator> valves_;  // the panel's; none for another template
  cv::Mat gray_;
};

/// The default camera (CameraParams{}) with its intrinsics scaled to an image of cols x rows
/// px (same field of view across the width, square-ish pixels kept, principal point at the
/// centre): the camera for an image of unknown origin, e.g. a photograph.
CameraParams DefaultCameraForImage(int cols, int rows);

/// The arm's links and jaws in the camera frame, as spheres along the chain from the elbow to
/// the jaws, from the joint angles alone (the encoders): what a robot's self-filter masks.
std::vector<Occluder> ArmOccluders(const ArmParams& arm, const CameraParams& camera,
                                   const ArmJoints& q);

class CameraPipeline {
 public:
  /// Renderer, noise (seeded from scenario.seed) and vision for the scenario; the template is
  /// read from scenario.panel.template_image. Throws std::runtime_error if it cannot be read or
  /// no GL context can be made.
  explicit CameraPipeline(const Scenario& scenario);
  CameraPipeline(const Scenario& scenario, const cv::Mat& template_bgr);

  /// Renders the scene, degrades the frame, detects. Valid frame in frame() afterwards.
  std::optional<PanelDetection> Process(const SceneState& scene,
                                        const std::optional<Pose3>& prior_X_CP);

  /// Per-stage timing from now on (an empty function switches it off).
  void SetClock(SecondsClock clock) { clock_ = std::move(clock); }
  /// With a prior and no image noise, render only the region tracking reads
  /// (PanelDetector::TrackingRegion), and the whole frame again only if tracking fails: the
  /// same detections for less render (llvmpipe shades only the region). frame() then shows
  /// the scene only where vision read it, so leave this off (the default) when frames are
  /// saved, filmed or exported.
  void RenderOnlyWhatVisionReads(bool on) { regions_ = on; }
  /// Measure only valve k's handle angle (the task's: the loop reads no other), or every
  /// valve's (nullopt, the default; the saved frames and the bag draw them all).
  void MeasureOnlyValve(std::optional<int> k) { only_valve_ = k; }
  const VisionTimings& timings() const { return timings_; }
  /// The last frame as the detector saw it (BGR, after noise; converted from the renderer's
  /// buffer on the first call after Process when there is no noise).
  const cv::Mat& frame();
  const DetectorDiagnostics& diagnostics() const { return vision_.detector().diagnostics(); }
  /// Why the last frame gave no detection (DescribeCheck), "detected" if it gave one.
  std::string MissReason() const { return DescribeCheck(diagnostics().outcome); }
  Renderer& renderer() { return renderer_; }

 private:
  Renderer renderer_;
  ImageNoise noise_;
  VisionPipeline vision_;
  SecondsClock clock_;
  VisionTimings timings_;
  cv::Mat frame_;
  bool frame_ready_ = false;       // frame_ holds the last Process's frame
  bool regions_ = false;           // RenderOnlyWhatVisionReads
  std::optional<int> only_valve_;  // MeasureOnlyValve
  cv::Mat bgra_;                   // header over the renderer's buffer (the last frame, no noise)
  ArmParams arm_;                  // for ArmOccluders
  CameraParams camera_;            // ... (the mount)
  std::vector<Occluder> occluders_;
};

}  // namespace valvesim
