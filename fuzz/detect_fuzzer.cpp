// libFuzzer target: `valvesim detect` on image bytes: the bounded decoder the CLI uses
// (app/input_checks.hpp) and the vision pipeline (vision/camera_pipeline.hpp) with the shipped
// template and the default camera scaled to the image, as detect does. Decoding either returns
// an image or throws std::invalid_argument; the pipeline never throws on a decoded image.
// Images are limited to 2048 px a side here (the CLI allows more) so that an input runs fast.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "app/input_checks.hpp"
#include "vision/camera_pipeline.hpp"

using namespace valvesim;

namespace {

CameraParams CameraFor(int width_px, int height_px) {
  CameraParams c;
  const double s = static_cast<double>(width_px) / c.width_px;
  c.fx_px *= s;
  c.fy_px *= s;
  c.cx_px = (c.cx_px + 0.5) * s - 0.5;
  c.cy_px = (c.cy_px + 0.5) * s - 0.5 + 0.5 * (height_px - c.height_px * s);
  c.width_px = width_px;
  c.height_px = height_px;
  return c;
}

VisionPipeline& PipelineFor(int width_px, int height_px) {
  static const cv::Mat tpl =
      ReadImageFile(std::string(VALVESIM_SOURCE_DIR) + "/assets/panel_template.png");
  static std::map<std::pair<int, int>, std::unique_ptr<VisionPipeline>> cache;
  auto& slot = cache[{width_px, height_px}];
  if (!slot) {
    if (cache.size() > 64) cache.clear();
    slot = std::make_unique<VisionPipeline>(CameraFor(width_px, height_px), PanelParams{},
                                            VisionParams{}, tpl);
  }
  return *cache[{width_px, height_px}];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cv::Mat image;
  try {
    image = DecodeImageBytes(std::string(reinterpret_cast<const char*>(data), size), 2048);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  PipelineFor(image.cols, image.rows).Analyze(image, std::nullopt);
  return 0;
}
