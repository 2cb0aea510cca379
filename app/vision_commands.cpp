#include "app/vision_commands.hpp"

#include <opencv2/imgcodecs.hpp>
#include <ostream>

#include "app/commands.hpp"
#include "scenarios/scenario_io.hpp"
#include "vision/panel_template.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;

void WritePng(const fs::path& file, const cv::Mat& image) {
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  if (!cv::imwrite(file.string(), image)) {
    throw UsageError("cannot write the image " + file.string());
  }
}

}  // namespace

int TemplateCommand(const TemplateOptions& options, std::ostream& out) {
  PanelParams panel;
  if (!options.scenario.empty()) {
    LoadOptions load;
    load.data_dir = DataDir();
    panel = LoadScenarioFile(options.scenario, load).panel;
  }
  const cv::Mat image = GeneratePanelTemplate(panel, options.width_px);
  WritePng(options.out_file, image);
  out << "wrote " << options.out_file.string() << " (" << image.cols << "x" << image.rows
      << " px)\n";
  return kExitSuccess;
}

}  // namespace valvesim
