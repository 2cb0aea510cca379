#include "app/vision_commands.hpp"

#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <ostream>
#include <string_view>
#include <vector>

#include "app/atomic_file.hpp"
#include "app/camera_outputs.hpp"
#include "app/commands.hpp"
#include "app/episodes.hpp"
#include "app/image_outputs.hpp"
#include "app/input_checks.hpp"
#include "app/interrupt.hpp"
#include "app/rendered_perception.hpp"
#include "scenarios/json_archive.hpp"
#include "scenarios/output_files.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/simulation.hpp"
#include "vision/camera_pipeline.hpp"
#include "vision/draw_detection.hpp"
#include "vision/panel_template.hpp"
#include "vision/renderer.hpp"

namespace valvesim {
namespace fs = std::filesystem;

int TemplateCommand(const TemplateOptions& options, std::ostream& out) {
  if (options.width_px < kMinTemplateWidth_px || options.width_px > kMaxTemplateSide_px) {
    throw UsageError("--width: expected a width in [" + std::to_string(kMinTemplateWidth_px) +
                     ", " + std::to_string(kMaxTemplateSide_px) +
                     "] px (the template is the renderer's texture), got " +
                     std::to_string(options.width_px));
  }
  PanelParams panel;
  if (!options.scenario.empty()) {
    LoadOptions load;
    load.data_dir = DataDir();
    panel = LoadScenarioFile(options.scenario, load).panel;
  }
  PrepareOutput(options.out_file, "the template");
  CheckNotAnInput(options.out_file, {options.scenario});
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
  const Scenario scenario = LoadSimulatedScenario(options.scenario, load);
  if (!(options.at_s >= 0.0 && options.at_s <= scenario.sim.duration_s)) {  // NaN too
    throw UsageError(
        "--at: expected a time in [0, sim.duration_s = " + FormatNumber(scenario.sim.duration_s) +
        "] s, got " + FormatNumber(options.at_s));
  }
  CheckScenarioInputs(scenario, options.scenario.string(), {.camera = true});
  CheckRenderingAvailable(scenario);
  PrepareOutput(options.out_file, "the frame");
  CheckNotAnInput(options.out_file, {options.scenario, scenario.panel.template_image});
  // The episode `valvesim run` plays (the same model, perception and seed) up to --at; the
  // frame is the last one its camera took, with what vision made of it then.
  ModelSource source;
  const DmpModel model = ObtainModel(scenario, std::cerr, &source);
  std::unique_ptr<RenderedPerception> camera;
  if (scenario.camera.mode == "render") camera = std::make_unique<RenderedPerception>(scenario);
  Simulation sim(scenario, {.mode = EpisodeSpec::Mode::kReproduce, .model = &model},
                 {.perception = camera.get()});
  // The time and phase stamped on the last frame, as `run` stamps it (app/camera_outputs.hpp).
  double frame_t_s = 0.0;
  const char* frame_phase = PhaseLabel(nullptr, false);
  for (std::int64_t frames = 0;
       sim.time_s() + 0.5 * scenario.sim.physics_dt_s < options.at_s && sim.Step();) {
    ThrowIfInterrupted();
    if (camera && camera->frames() != frames) {
      frames = camera->frames();
      frame_t_s = sim.record().t_s;  // the time of the state the frame is of
      frame_phase = PhaseLabel(sim.last_command(), false);
    }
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
    frame_t_s = sim.time_s();
  }
  WritePng(options.out_file,
           options.annotate ? AnnotateFrame(frame, d, scenario, frame_t_s, frame_phase) : frame);
  out << "wrote " << options.out_file.string() << " (t = " << sim.time_s() << " s, " << frame.cols
      << "x" << frame.rows << " px)\n";
  return kExitSuccess;
}

}  // namespace valvesim
