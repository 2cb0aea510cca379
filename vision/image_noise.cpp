#include "vision/image_noise.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/rng.hpp"

namespace valvesim {

namespace {
constexpr std::size_t kTableSize = std::size_t{1} << 20;
}

ImageNoise::ImageNoise(const CameraParams& camera, std::uint64_t seed)
    : noise_std_(camera.image_noise_std), blur_sigma_px_(camera.blur_sigma_px), seed_(seed) {
  if (noise_std_ <= 0.0) return;
  Rng rng(seed, "camera_noise_table");
  table_.resize(kTableSize);
  for (auto& v : table_) {
    v = static_cast<std::int16_t>(std::clamp(std::lround(rng.Normal() * 16.0), -32000L, 32000L));
  }
}

bool ImageNoise::enabled() const { return noise_std_ > 0.0 || blur_sigma_px_ > 0.0; }

void ImageNoise::Apply(cv::Mat* image) {
  if (blur_sigma_px_ > 0.0) {
    cv::GaussianBlur(*image, blurred_, cv::Size(), blur_sigma_px_, blur_sigma_px_,
                     cv::BORDER_REFLECT);
    blurred_.copyTo(*image);
  }
  if (noise_std_ <= 0.0) return;
  // One stream per frame, so a frame's noise does not depend on how many rows came before.
  Rng rng(seed_ + frame_, "camera_noise");
  ++frame_;
  const int channels = image->channels();
  const int cols = image->cols;
  // Fixed-point gain: noise = table * std / 16, rounded.
  const auto gain = static_cast<std::int32_t>(std::lround(noise_std_ * 256.0));
  for (int r = 0; r < image->rows; ++r) {
    const std::size_t offset = rng.UniformIndex(kTableSize - static_cast<std::size_t>(cols));
    const std::int16_t* n = table_.data() + offset;
    std::uint8_t* px = image->ptr<std::uint8_t>(r);
    for (int c = 0; c < cols; ++c) {
      const std::int32_t d = (n[c] * gain + (1 << 11)) >> 12;  // (x16) * (x256) / 4096
      for (int ch = 0; ch < channels; ++ch) {
        std::uint8_t& v = px[c * channels + ch];
        v = static_cast<std::uint8_t>(std::clamp(static_cast<std::int32_t>(v) + d, 0, 255));
      }
    }
  }
}

}  // namespace valvesim
