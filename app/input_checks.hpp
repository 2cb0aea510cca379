#pragma once
// The checks every command runs before it starts work, beyond what the scenario loader checks
// (scenarios/scenario_io.hpp): what lies in the files a scenario refers to, images, the
// rendering environment. `validate` runs the same ones, so it accepts exactly what `run`
// accepts. Problems are collected and thrown at once, each naming the scenario file, the JSON
// path of the field that refers to the file, the file and what is wrong in it.
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <stdexcept>
#include <string>

#include "core/scenario.hpp"

namespace valvesim {

/// Something the machine lacks (no usable OSMesa/llvmpipe): exit 2, with what to install.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Image limits. A panel template is also the renderer's texture: llvmpipe's largest texture
/// side is 16384; 8192 keeps the upload (~140 ms at 800 px) and memory (200 MB) bounded. Any
/// image read (templates, `detect` images) is at most 50 million pixels (150 MB as BGR).
inline constexpr int kMinImageSide_px = 16;
inline constexpr int kMaxTemplateSide_px = 8192;
inline constexpr double kMaxImagePixels = 5e7;

/// The width and height an image file declares in its header (PNG, JPEG, BMP), read without
/// decoding it; throws std::invalid_argument with what is wrong when the bytes are none of those.
cv::Size ImageSizeFromHeader(const std::string& bytes);

/// Decodes image bytes (8-bit BGR) of at most max_side_px per side and kMaxImagePixels, at
/// least kMinImageSide_px per side, checking the header's size before decoding (a small file
/// may declare a huge image). Throws std::invalid_argument saying what is wrong (not an image,
/// corrupt, too small or too large); the caller says which file and field.
cv::Mat DecodeImageBytes(const std::string& bytes, int max_side_px = 1 << 20);

/// ReadTextFile (missing, a folder, too large, ...) then DecodeImageBytes; the same throws.
cv::Mat ReadImageFile(const std::filesystem::path& file, int max_side_px = 1 << 20);

/// What a command needs of a scenario's files. With `demonstrations` (run, render: they learn
/// from demonstrations.files), each file parses and the set learns (LearnDmp's checks), or
/// the saved model of dmp.model loads when there is one; with
/// `camera` (camera.mode "render", or the render command), the panel template is a readable
/// image within the limits that yields enough ORB features. Throws ScenarioError for `source`
/// with every problem.
struct InputNeeds {
  bool demonstrations = true;
  bool camera = false;
};
void CheckScenarioInputs(const Scenario& s, const std::string& source, InputNeeds needs);

/// Whether `run` (and `demos`) will render with this scenario.
inline bool RendersCamera(const Scenario& s) { return s.camera.mode == "render"; }

/// An off-screen OpenGL context can be made (OSMesa, llvmpipe). Throws EnvironmentError.
void CheckRenderingAvailable(const Scenario& s);

}  // namespace valvesim
