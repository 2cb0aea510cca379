#include "app/input_checks.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "core/dmp.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/dmp_io.hpp"
#include "scenarios/scenario_io.hpp"
#include "vision/camera_pipeline.hpp"
#include "vision/gl_context.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;

std::uint32_t BigEndian(const std::string& b, std::size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

std::int64_t LittleEndian32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return static_cast<std::int32_t>(v);
}

cv::Size JpegSize(const std::string& b) {
  std::size_t i = 2;
  while (i + 9 < b.size()) {
    if (static_cast<unsigned char>(b[i]) != 0xFF) throw std::invalid_argument("a corrupt JPEG");
    const unsigned marker = static_cast<unsigned char>(b[i + 1]);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    const std::uint32_t length = BigEndian(b, i + 2, 2);
    const bool sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof)
      return {static_cast<int>(BigEndian(b, i + 7, 2)), static_cast<int>(BigEndian(b, i + 5, 2))};
    if (length < 2) throw std::invalid_argument("a corrupt JPEG");
    i += 2 + length;
  }
  throw std::invalid_argument("a corrupt JPEG (no frame header)");
}

/// cv::imdecode with the process's stderr sent to a temporary file meanwhile: libpng and
/// libjpeg print their complaints about a damaged file there; the caller reports the failure.
cv::Mat DecodeQuietly(const std::vector<unsigned char>& bytes) {
  std::fflush(stderr);
  FILE* sink = std::tmpfile();
  const int saved = sink ? ::dup(STDERR_FILENO) : -1;
  if (saved < 0 || ::dup2(::fileno(sink), STDERR_FILENO) < 0) {
    if (saved >= 0) ::close(saved);
    if (sink) std::fclose(sink);
    return cv::imdecode(bytes, cv::IMREAD_COLOR);
  }
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    image.release();
  }
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::fclose(sink);
  return image;
}

// A problem of the scenario's field `pointer`, about the file it names.
LoadError FileIssue(const std::string& pointer, const std::string& file, const std::string& what) {
  return {pointer, file + ": " + what};
}

void CheckDemonstrations(const Scenario& s, std::vector<LoadError>* errors) {
  std::vector<Demonstration> demos;
  const std::size_t before = errors->size();
  for (std::size_t i = 0; i < s.demonstrations.files.size(); ++i) {
    const std::string& file = s.demonstrations.files[i];
    const std::string pointer = "/demonstrations/files/" + std::to_string(i);
    try {
      demos.push_back(ReadDemonstrationCsv(file));
    } catch (const ScenarioError& e) {
      for (const LoadError& d : e.errors()) {
        errors->push_back(
            FileIssue(pointer, file, (d.pointer.empty() ? "" : d.pointer + ": ") + d.message));
      }
    }
  }
  if (demos.empty() || errors->size() != before) return;
  try {
    LearnDmp(demos, s.dmp);
  } catch (const std::invalid_argument& e) {
    errors->push_back(
        {"/demonstrations/files",
         std::string("expected demonstrations a DMP can be learnt from: ") + e.what()});
  }
}

// A saved model (dmp.model) replaces learning: it must load (its own checks, dmp_io.hpp).
void CheckModel(const Scenario& s, std::vector<LoadError>* errors) {
  try {
    LoadDmpModel(s.dmp.model);
  } catch (const ScenarioError& e) {
    for (const LoadError& d : e.errors()) {
      errors->push_back(FileIssue("/dmp/model", s.dmp.model,
                                  (d.pointer.empty() ? "" : d.pointer + ": ") + d.message));
    }
  }
}

void CheckTemplate(const Scenario& s, std::vector<LoadError>* errors) {
  const std::string& file = s.panel.template_image;
  cv::Mat image;
  try {
    image = ReadImageFile(file, kMaxTemplateSide_px);
  } catch (const std::invalid_argument& e) {
    errors->push_back(FileIssue("/panel/template_image", file, e.what()));
    return;
  }
  try {
    VisionPipeline vision(s.camera, s.panel, s.vision, image);
  } catch (const std::invalid_argument& e) {
    errors->push_back(FileIssue("/panel/template_image", file,
                                std::string("expected a textured panel image the detector can "
                                            "find features in: ") +
                                    e.what()));
  }
}

}  // namespace

cv::Size ImageSizeFromHeader(const std::string& b) {
  if (b.size() >= 24 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
      b.compare(12, 4, "IHDR") == 0) {
    return {static_cast<int>(std::min<std::uint32_t>(BigEndian(b, 16, 4), 1u << 30)),
            static_cast<int>(std::min<std::uint32_t>(BigEndian(b, 20, 4), 1u << 30))};
  }
  if (b.size() >= 4 && static_cast<unsigned char>(b[0]) == 0xFF &&
      static_cast<unsigned char>(b[1]) == 0xD8) {
    return JpegSize(b);
  }
  if (b.size() >= 26 && b.compare(0, 2, "BM") == 0) {
    const std::int64_t w = LittleEndian32(b, 18), h = LittleEndian32(b, 22);
    return {static_cast<int>(std::min<std::int64_t>(std::abs(w), 1 << 30)),
            static_cast<int>(std::min<std::int64_t>(std::abs(h), 1 << 30))};
  }
  throw std::invalid_argument(b.empty() ? "an empty file, not an image"
                                        : "not a PNG, JPEG or BMP image");
}

cv::Mat ReadImageFile(const fs::path& file, int max_side_px) {
  std::string bytes;
  try {
    bytes = ReadTextFile(file);
  } catch (const ScenarioError& e) {
    throw std::invalid_argument(e.errors().empty() ? "cannot read the file"
                                                   : e.errors()[0].message);
  }
  return DecodeImageBytes(bytes, max_side_px);
}

cv::Mat DecodeImageBytes(const std::string& bytes, int max_side_px) {
  const cv::Size size = ImageSizeFromHeader(bytes);
  if (size.width < kMinImageSide_px || size.height < kMinImageSide_px) {
    throw std::invalid_argument("expected an image of at least " +
                                std::to_string(kMinImageSide_px) + " x " +
                                std::to_string(kMinImageSide_px) + " px, got " +
                                std::to_string(size.width) + " x " + std::to_string(size.height));
  }
  const int max_side = std::min(max_side_px, 1 << 20);
  if (size.width > max_side || size.height > max_side ||
      static_cast<double>(size.width) * size.height > kMaxImagePixels) {
    throw std::invalid_argument("expected an image of at most " + std::to_string(max_side) +
                                " px a side and " + FormatNumber(kMaxImagePixels) +
                                " pixels, got " + std::to_string(size.width) + " x " +
                                std::to_string(size.height));
  }
  const std::vector<unsigned char> data(bytes.begin(), bytes.end());
  cv::Mat image;
  try {
    image = DecodeQuietly(data);
  } catch (const cv::Exception&) {
    image.release();
  }
  // A JPEG's EXIF orientation may turn the decoded image by 90 degrees.
  const bool as_declared = (image.cols == size.width && image.rows == size.height) ||
                           (image.cols == size.height && image.rows == size.width);
  if (image.empty() || !as_declared) {
    throw std::invalid_argument("a corrupt or truncated image (" + std::to_string(size.width) +
                                " x " + std::to_string(size.height) + " px declared)");
  }
  return image;
}

void CheckScenarioInputs(const Scenario& s, const std::string& source, InputNeeds needs) {
  std::vector<LoadError> errors;
  if (needs.demonstrations && !s.dmp.model.empty()) CheckModel(s, &errors);
  if (needs.demonstrations && s.dmp.model.empty()) CheckDemonstrations(s, &errors);
  if (needs.camera) CheckTemplate(s, &errors);
  if (!errors.empty()) throw ScenarioError(source, std::move(errors));
}

void CheckRenderingAvailable(const Scenario& s) {
  try {
    GlContext context(kMinImageSide_px, kMinImageSide_px, s.vision.render_threads);
  } catch (const std::runtime_error& e) {
    throw EnvironmentError(std::string("the rendered camera (camera.mode \"render\") needs an "
                                       "off-screen OpenGL context: ") +
                           e.what() +
                           "; install Mesa's OSMesa (Debian: libosmesa6), or run with --set "
                           "camera/mode=model");
  }
}

}  // namespace valvesim
