#pragma once
// The rendered camera as the loop's perception: OSMesa frame -> blur/noise -> ORB + Hough
// (vision/camera_pipeline.hpp). The run's saved frames and video are made from frame() and
// detection() (app/camera_outputs.hpp).
#include <cstdint>
#include <memory>

#include "sim/perception.hpp"
#include "sim/run_observer.hpp"
#include "vision/camera_pipeline.hpp"

namespace valvesim {

class RenderedPerception final : public Perception {
 public:
  /// Throws std::runtime_error if the template cannot be read or no GL context can be made.
  explicit RenderedPerception(const Scenario& scenario);

  bool Observe(const SceneState& scene, const std::optional<Pose3>& prior_X_CP,
               PanelDetection* out) override;
  /// The detector's failed check (vision/detector_checks.hpp) in the last frame.
  std::string MissReason() const override { return pipeline_.MissReason(); }

  /// Render only what vision reads (CameraPipeline::RenderOnlyWhatVisionReads): for runs whose
  /// frames nobody keeps.
  void RenderOnlyWhatVisionReads(bool on) { pipeline_.RenderOnlyWhatVisionReads(on); }
  /// CameraPipeline::MeasureOnlyValve.
  void MeasureOnlyValve(std::optional<int> k) { pipeline_.MeasureOnlyValve(k); }
  /// Per-stage vision timing, measured with `clock` (which must outlive this object).
  void MeasureWith(WallClock* clock);
  const VisionTimings& timings() const { return pipeline_.timings(); }

  /// The last frame observed (BGR, as vision saw it) and what was detected in it; frames()
  /// counts them (0: none yet, frame() is then empty).
  const cv::Mat& frame() { return pipeline_.frame(); }
  const std::optional<PanelDetection>& detection() const { return detection_; }
  std::int64_t frames() const { return frame_index_; }

 private:
  CameraPipeline pipeline_;
  std::int64_t frame_index_ = 0;
  std::optional<PanelDetection> detection_;
};

}  // namespace valvesim
