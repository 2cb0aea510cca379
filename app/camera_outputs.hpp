#pragma once
// The camera outputs of a run (output.save_frames_every, output.video): every rendered frame
// with the detection (vision/draw_detection.hpp), the simulated time and the task phase drawn;
// every N-th as frames/frame_NNNNNN_tT.TTTs.png, all of them in camera.avi
// (app/camera_video.hpp). Both are written inside the run's staging folder and published with it.
#include <cstdint>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "app/camera_video.hpp"
#include "app/rendered_perception.hpp"
#include "core/intervention.hpp"
#include "core/scenario.hpp"
#include "sim/run_observer.hpp"

namespace valvesim {

/// The task phase to show: the intervention's last command's, "start" before its first control
/// tick (cmd null), "passive" in a passive episode.
const char* PhaseLabel(const InterventionCommand* cmd, bool passive);

/// A camera frame as a run shows it: the detection drawn, then the time (s) and the phase.
cv::Mat AnnotateFrame(const cv::Mat& frame, const std::optional<PanelDetection>& detection,
                      const Scenario& scenario, double t_s, std::string_view phase);

/// The file name of saved frame `index` (counted from 0) taken at t_s: "frame_000020_t2.001s.png".
std::string SavedFrameName(std::int64_t index, double t_s);

class CameraOutputs {
 public:
  /// Frames go to dir/frames, the video to dir/camera.avi, as scenario.output asks (neither
  /// without the rendered camera). Throws OutputError.
  CameraOutputs(const Scenario& scenario, const std::filesystem::path& dir);

  /// Measures its own cost with `clock` (which must outlive this object), for timing.json.
  void MeasureWith(WallClock* clock) { clock_ = clock; }

  /// After every Simulation::Step: a frame `camera` took in that step (stamped t_s, the state
  /// after the step) is annotated with t_s and `phase`, saved and encoded as asked.
  void AfterStep(RenderedPerception* camera, double t_s, std::string_view phase);

  /// Publishes the video inside the folder. Throws OutputError.
  void Commit();

  bool active() const { return save_every_ > 0 || video_.has_value(); }
  std::int64_t video_frames() const { return video_ ? video_->frames() : 0; }
  double seconds() const { return seconds_; }  // wall time spent annotating and writing

 private:
  const Scenario& scenario_;
  std::filesystem::path frames_dir_;
  int save_every_ = 0;
  std::optional<CameraVideo> video_;
  std::int64_t frames_seen_ = 0;
  WallClock* clock_ = nullptr;
  double seconds_ = 0.0;
};

}  // namespace valvesim
