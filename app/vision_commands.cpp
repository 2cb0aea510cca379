#include "app/vision_commands.hpp"

#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <ostream>
#include <string_view>
#include <vector>

#include "app/atomic_file.hpp"
#include "app/commands.hpp"
#include "app/episodes.hpp"
#include "app/rendered_perception.hpp"
#include "scenarios/json_archive.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/simulation.hpp"
#include "vision/camera_pipeline.hpp"
#include "vision/draw_detection.hpp"
#include "vision/panel_template.hpp"
#include "vision/renderer.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;

// Atomically, as every output (a temporary renamed into place).
void WritePng(const fs::path& file, const cv::Mat& image) {
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw UsageError("cannot encode " + file.string());
  WriteFileAtomic(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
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

int RenderCommand(const RenderOptions& options, std::ostream& out) {
  LoadOptions load;
  load.data_dir = DataDir();
  load.overrides = options.overrides;
  const Scenario scenario = LoadScenarioFile(options.scenario, load);
  if (options.at_s < 0.0 || options.at_s > scenario.sim.duration_s) {
    throw UsageError(
        "--at must be in [0, sim.duration_s = " + std::to_string(scenario.sim.duration_s) +
        "] s, got " + std::to_string(options.at_s));
  }
  // The episode `valvesim run` plays (the same model, perception and seed) up to --at; the
  // frame is the last one its camera took, with what vision made of it then.
  ModelSource source;
  const DmpModel model = ObtainModel(scenario, std::cerr, &source);
  std::unique_ptr<RenderedPerception> camera;
  if (scenario.camera.mode == "render")
    camera = std::make_unique<RenderedPerception>(scenario, fs::path{}, 0);
  Simulation sim(scenario, {.mode = EpisodeSpec::Mode::kReproduce, .model = &model},
                 {.perception = camera.get()});
  while (sim.time_s() + 0.5 * scenario.sim.physics_dt_s < options.at_s && sim.Step()) {
  }
  cv::Mat frame;
  std::optional<PanelDetection> d;
  if (camera && camera->frames() > 0) {
    frame = camera->frame();
    d = camera->detection();
  } else {  // before the first camera tick, or a run without the rendered camera
    CameraPipeline pipeline(scenario);
    d = pipeline.Process(sim.scene_state(), std::nullopt);
    frame = pipeline.frame().clone();
  }
  WritePng(options.out_file,
           options.annotate ? DrawDetection(frame, d, scenario.camera, scenario.panel) : frame);
  out << "wrote " << options.out_file.string() << " (t = " << sim.time_s() << " s, " << frame.cols
      << "x" << frame.rows << " px)\n";
  return kExitSuccess;
}

}  // namespace valvesim
