#pragma once
// Seeded image degradation of a rendered frame: Gaussian blur (camera.blur_sigma_px), then
// additive Gaussian noise on the 8-bit intensities (camera.image_noise_std), the same sample
// on the three channels of a pixel (sensor luminance noise). Deterministic: the noise comes
// from Rng(seed, "camera_noise"); frame n of a run always gets the same noise.
//
// Cost: sampling 300k normals per frame would cost more than rendering, so a table of 2^20
// standard normal samples (quantised to 1/16) is drawn once and each row of each frame reads
// it from an offset drawn from the stream. Rows are thus independent draws of one large
// sample; pixels within a row are independent.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "core/camera_model.hpp"

namespace valvesim {

class ImageNoise {
 public:
  ImageNoise(const CameraParams& camera, std::uint64_t seed);

  /// True if blur or noise is enabled.
  bool enabled() const;
  /// Degrades `image` (8UC3 or 8UC1) in place.
  void Apply(cv::Mat* image);

 private:
  double noise_std_;
  double blur_sigma_px_;
  std::uint64_t seed_;
  std::uint64_t frame_ = 0;
  std::vector<std::int16_t> table_;  // standard normal x 16
  cv::Mat blurred_;
};

}  // namespace valvesim
