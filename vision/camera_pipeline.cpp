#include "vision/camera_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace valvesim {
namespace {

int PinOpenCvThreads(int threads) {
  cv::setNumThreads(threads);
  return threads;
}

cv::Mat ReadTemplate(const std::string& file) {
  cv::Mat img = cv::imread(file, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error("cannot read the panel template " + file);
  return img;
}

}  // namespace

VisionPipeline::VisionPipeline(const CameraParams& camera, const PanelParams& panel,
                               const VisionParams& vision, const cv::Mat& template_bgr)
    : opencv_threads_(PinOpenCvThreads(vision.opencv_threads)),
      detector_(camera, panel, vision, template_bgr),
      valves_(std::in_place, camera, panel, vision) {}

VisionPipeline::VisionPipeline(const CameraParams& camera, const Eigen::Vector2d& face_size_m,
                               const VisionParams& vision, const cv::Mat& template_bgr)
    : opencv_threads_(PinOpenCvThreads(vision.opencv_threads)),
      detector_(camera, face_size_m, vision, template_bgr) {}

std::optional<PanelDetection> VisionPipeline::Analyze(const cv::Mat& image,
                                                      const std::optional<Pose3>& prior_X_CP,
                                                      StageTimer* timer,
                                                      const std::vector<Occluder>& occluders,
                                                      std::optional<int> only_valve) {
  const int channels = image.channels();
  if (image.depth() != CV_8U || (channels != 1 && channels != 3 && channels != 4)) {
    throw std::invalid_argument("VisionPipeline: expected an 8-bit BGR, BGRA or grey image");
  }
  if (channels == 1) {
    image.copyTo(gray_);
  } else {
    cv::cvtColor(image, gray_, channels == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  }
  if (timer) timer->Lap(VisionStage::kNoise);
  std::optional<PanelDetection> d = detector_.Detect(gray_, prior_X_CP, timer);
  if (d && valves_) valves_->Estimate(gray_, d->X_CP, &d->valve_angle_rad, occluders, only_valve);
  if (timer) timer->Lap(VisionStage::kValves);
  return d;
}

CameraParams DefaultCameraForImage(int cols, int rows) {
  CameraParams c;
  const double s = static_cast<double>(cols) / c.width_px;
  c.fx_px *= s;
  c.fy_px *= s;
  c.cx_px = (c.cx_px + 0.5) * s - 0.5;
  c.cy_px = (c.cy_px + 0.5) * s - 0.5 + 0.5 * (rows - c.height_px * s);
  c.width_px = cols;
  c.height_px = rows;
  return c;
}

std::vector<Occluder> ArmOccluders(const ArmParams& arm, const CameraParams& camera,
                                   const ArmJoints& q) {
  // Spheres every 2 cm from the elbow joint to the tip of the jaws, wide enough for the
  // thickest link and for the open jaws with a margin.
  constexpr double kStep_m = 0.02;
  const double radius_m =
      std::max({arm.elevation.link_radius_m, arm.elbow.link_radius_m, arm.roll.link_radius_m,
                arm.gripper.open_width_m / 2.0 + arm.gripper.jaw_length_m / 2.0}) +
      0.01;
  const Pose3 X_CA = camera.X_BC().inverse() * X_BA(arm);
  const std::array<Pose3, 5> X_AL = ArmLinkPoses_A(arm, q);
  std::vector<Vec3> chain = {X_AL[1].translation(), X_AL[2].translation(), X_AL[3].translation(),
                             X_AL[4].translation(),
                             X_AL[4] * Vec3(0.0, 0.0, 0.5 * arm.gripper.jaw_length_m)};
  std::vector<Occluder> out;
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
    const Vec3 a = X_CA * chain[i];
    const Vec3 b = X_CA * chain[i + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kStep_m)));
    for (int j = 0; j <= n; ++j)
      out.push_back({a + (b - a) * (static_cast<double>(j) / n), radius_m});
  }
  return out;
}

CameraPipeline::CameraPipeline(const Scenario& scenario)
    : CameraPipeline(scenario, ReadTemplate(scenario.panel.template_image)) {}

CameraPipeline::CameraPipeline(const Scenario& scenario, const cv::Mat& template_bgr)
    : renderer_(scenario, template_bgr),
      noise_(scenario.camera, scenario.seed),
      vision_(scenario.camera, scenario.panel, scenario.vision, template_bgr),
      arm_(scenario.arm),
      camera_(scenario.camera) {}

std::optional<PanelDetection> CameraPipeline::Process(const SceneState& scene,
                                                      const std::optional<Pose3>& prior_X_CP) {
  StageTimer timer(&clock_, &timings_);
  std::optional<cv::Rect> region;
  if (regions_ && prior_X_CP && !noise_.enabled()) {
    region = vision_.detector().TrackingRegion(*prior_X_CP);
  }
  bgra_ = region ? renderer_.RenderBgra(scene, *region) : renderer_.RenderBgra(scene);
  // Without noise, vision reads the renderer's buffer as it is (grey straight from BGRA: the
  // same values as through BGR) and the BGR frame is made only if someone asks for it.
  frame_ready_ = noise_.enabled();
  if (frame_ready_) cv::cvtColor(bgra_, frame_, cv::COLOR_BGRA2BGR);
  timer.Lap(VisionStage::kRender);
  if (frame_ready_) noise_.Apply(&frame_);
  occluders_ = ArmOccluders(arm_, camera_, scene.q_arm);
  std::optional<PanelDetection> d =
      vision_.Analyze(frame_ready_ ? frame_ : bgra_, prior_X_CP, &timer, occluders_, only_valve_);
  if (region && !vision_.detector().diagnostics().tracked) {
    // Tracking failed and the search went on over a frame drawn only in the region: draw all
    // of it and search again, as without regions.
    bgra_ = renderer_.RenderBgra(scene);
    timer.Lap(VisionStage::kRender);
    d = vision_.Analyze(bgra_, prior_X_CP, &timer, occluders_, only_valve_);
    region.reset();
  }
  ++timings_.frames;
  timings_.region_renders += region ? 1 : 0;
  const DetectorDiagnostics& diag = vision_.detector().diagnostics();
  timings_.tracked_frames += diag.tracked ? 1 : 0;
  timings_.full_frame_searches += diag.tracked ? 0 : 1;
  return d;
}

const cv::Mat& CameraPipeline::frame() {
  if (!frame_ready_ && !bgra_.empty()) {
    cv::cvtColor(bgra_, frame_, cv::COLOR_BGRA2BGR);
    frame_ready_ = true;
  }
  return frame_;
}

}  // namespace valvesim
