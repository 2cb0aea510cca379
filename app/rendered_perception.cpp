#include "app/rendered_perception.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "app/atomic_file.hpp"
#include "vision/draw_detection.hpp"

namespace valvesim {

RenderedPerception::RenderedPerception(const Scenario& scenario, std::filesystem::path frames_dir,
                                       int save_every)
    : scenario_(scenario),
      pipeline_(scenario),
      frames_dir_(std::move(frames_dir)),
      save_every_(save_every) {
  if (save_every_ > 0) std::filesystem::create_directories(frames_dir_);
}

void RenderedPerception::MeasureWith(WallClock* clock) {
  pipeline_.SetClock([clock] { return clock->Seconds(); });
}

bool RenderedPerception::Observe(const SceneState& scene, const std::optional<Pose3>& prior_X_CP,
                                 PanelDetection* out) {
  detection_ = pipeline_.Process(scene, prior_X_CP);
  const std::optional<PanelDetection>& detection = detection_;
  if (save_every_ > 0 && frame_index_ % save_every_ == 0) {
    const cv::Mat annotated =
        DrawDetection(pipeline_.frame(), detection, scenario_.camera, scenario_.panel);
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", annotated, png))
      throw std::runtime_error("cannot encode a frame as PNG");
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06lld.png", static_cast<long long>(frame_index_));
    WriteFileAtomic(frames_dir_ / name,
                    std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  }
  ++frame_index_;
  if (!detection) return false;
  *out = *detection;
  return true;
}

}  // namespace valvesim
