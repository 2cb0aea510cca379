#pragma once
// The camera tick's perception hook (docs/architecture.md, loop stage 2): what the loop calls to
// turn the scene the camera sees into a panel detection. Two implementations:
//   - the rendered pipeline (OSMesa + ORB + Hough), in vision/, adapted in app/ because sim/
//     does not link vision;
//   - ModelPerception (camera.mode "model"): detections drawn from a noise model of the true
//     relative pose, no pixels (sim/detection_model.hpp).
#include <optional>
#include <string>

#include "core/detection.hpp"
#include "core/scene.hpp"
#include "sim/detection_model.hpp"

namespace valvesim {

class Perception {
 public:
  virtual ~Perception() = default;
  /// One camera tick on the scene (true state). prior_X_CP: navigation's prediction of the panel
  /// in the camera, for tracking, or empty. Returns true and fills *out when the panel is seen.
  virtual bool Observe(const SceneState& scene, const std::optional<Pose3>& prior_X_CP,
                       PanelDetection* out) = 0;
  /// Why the last Observe saw no panel, for events.jsonl: the vision check that failed, with
  /// the value it measured and its threshold; empty when there is nothing to say.
  virtual std::string MissReason() const { return {}; }
};

class ModelPerception final : public Perception {
 public:
  explicit ModelPerception(const Scenario& scenario) : model_(scenario) {}
  bool Observe(const SceneState& scene, const std::optional<Pose3>&, PanelDetection* out) override {
    return model_.Detect(scene.X_WB, scene.valve_angle_rad, out);
  }

 private:
  DetectionModel model_;
};

}  // namespace valvesim
