#include "vision/camera_pipeline.hpp"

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
      valves_(camera, panel, vision) {}

std::optional<PanelDetection> VisionPipeline::Analyze(const cv::Mat& image,
                                                      const std::optional<Pose3>& prior_X_CP,
                                                      StageTimer* timer) {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw std::invalid_argument("VisionPipeline: expected an 8-bit BGR or grey image");
  }
  if (image.channels() == 3) {
    cv::cvtColor(image, gray_, cv::COLOR_BGR2GRAY);
  } else {
    image.copyTo(gray_);
  }
  if (timer) timer->Lap(VisionStage::kNoise);
  std::optional<PanelDetection> d = detector_.Detect(gray_, prior_X_CP, timer);
  if (d) {
    valves_.Estimate(gray_, d->X_CP, &d->valve_angle_rad);
  }
  if (timer) timer->Lap(VisionStage::kValves);
  return d;
}

CameraPipeline::CameraPipeline(const Scenario& scenario)
    : CameraPipeline(scenario, ReadTemplate(scenario.panel.template_image)) {}

CameraPipeline::CameraPipeline(const Scenario& scenario, const cv::Mat& template_bgr)
    : renderer_(scenario, template_bgr),
      noise_(scenario.camera, scenario.seed),
      vision_(scenario.camera, scenario.panel, scenario.vision, template_bgr) {}

std::optional<PanelDetection> CameraPipeline::Process(const SceneState& scene,
                                                      const std::optional<Pose3>& prior_X_CP) {
  StageTimer timer(&clock_, &timings_);
  renderer_.Render(scene).copyTo(frame_);
  timer.Lap(VisionStage::kRender);
  noise_.Apply(&frame_);
  std::optional<PanelDetection> d = vision_.Analyze(frame_, prior_X_CP, &timer);
  ++timings_.frames;
  return d;
}

}  // namespace valvesim
