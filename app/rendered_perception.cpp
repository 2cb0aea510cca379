#include "app/rendered_perception.hpp"

namespace valvesim {

RenderedPerception::RenderedPerception(const Scenario& scenario) : pipeline_(scenario) {}

void RenderedPerception::MeasureWith(WallClock* clock) {
  pipeline_.SetClock([clock] { return clock->Seconds(); });
}

bool RenderedPerception::Observe(const SceneState& scene, const std::optional<Pose3>& prior_X_CP,
                                 PanelDetection* out) {
  detection_ = pipeline_.Process(scene, prior_X_CP);
  ++frame_index_;
  if (!detection_) return false;
  *out = *detection_;
  return true;
}

}  // namespace valvesim
