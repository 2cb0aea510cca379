#include "app/camera_outputs.hpp"

#include <cstdio>

#include "app/image_outputs.hpp"
#include "vision/draw_detection.hpp"

namespace valvesim {

namespace fs = std::filesystem;

const char* PhaseLabel(const InterventionCommand* cmd, bool passive) {
  if (passive) return "passive";
  return cmd ? TaskPhaseName(cmd->phase) : "start";
}

cv::Mat AnnotateFrame(const cv::Mat& frame, const std::optional<PanelDetection>& detection,
                      const Scenario& scenario, double t_s, std::string_view phase) {
  cv::Mat annotated = DrawDetection(frame, detection, scenario.camera, scenario.panel);
  DrawTimeAndPhase(&annotated, t_s, phase);
  return annotated;
}

std::string SavedFrameName(std::int64_t index, double t_s) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06lld_t%.3fs.png", static_cast<long long>(index), t_s);
  return name;
}

CameraOutputs::CameraOutputs(const Scenario& scenario, const fs::path& dir)
    : scenario_(scenario), frames_dir_(dir / "frames") {
  if (scenario.camera.mode != "render") return;
  save_every_ = scenario.output.save_frames_every;
  if (save_every_ > 0) fs::create_directories(frames_dir_);
  if (scenario.output.video) {
    video_.emplace(dir / "camera.avi",
                   cv::Size(scenario.camera.width_px, scenario.camera.height_px),
                   scenario.camera.rate_hz);
  }
}

void CameraOutputs::AfterStep(RenderedPerception* camera, double t_s, std::string_view phase) {
  if (camera->frames() == frames_seen_) return;  // no camera frame in this step
  const std::int64_t index = frames_seen_;
  frames_seen_ = camera->frames();
  const bool save = save_every_ > 0 && index % save_every_ == 0;
  if (!save && !video_) return;
  const double t0 = clock_ ? clock_->Seconds() : 0.0;
  const cv::Mat annotated =
      AnnotateFrame(camera->frame(), camera->detection(), scenario_, t_s, phase);
  if (save) WritePng(frames_dir_ / SavedFrameName(index, t_s), annotated);
  if (video_) video_->Write(annotated);
  if (clock_) seconds_ += clock_->Seconds() - t0;
}

void CameraOutputs::Commit() {
  if (video_) video_->Commit();
}

}  // namespace valvesim
