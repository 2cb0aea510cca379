#include "app/image_outputs.hpp"

#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "app/atomic_file.hpp"
#include "app/commands.hpp"
#include "app/input_checks.hpp"
#include "scenarios/output_files.hpp"

namespace valvesim {

namespace fs = std::filesystem;

void PrepareOutput(const fs::path& file, const std::string& what) {
  std::error_code ec;
  if (file.has_parent_path() && !fs::exists(file.parent_path(), ec)) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) {
      throw OutputError("cannot write " + what + " " + file.string() +
                        ": cannot create its folder: " + ec.message());
    }
  }
  CheckOutputFile(file, what);
}

void WritePng(const fs::path& file, const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw UsageError("cannot encode " + file.string());
  WriteFileAtomic(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

cv::Mat ReadImage(const fs::path& file, const char* what, int max_side_px) {
  try {
    return ReadImageFile(file, max_side_px);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("cannot use the ") + what + " " + file.string() + ": " + e.what());
  }
}

}  // namespace valvesim
