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
namespace {

namespace fs = std::filesystem;

// Checked before the work: the folders on the way are created, the file must be writable.
void PrepareOutput(const fs::path& file, const std::string& what) {
  std::error_code ec;
  if (file.has_parent_path() && !fs::exists(file.parent_path(), ec)) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) {
      throw OutputError("cannot write " + what + " " + file.string() + ": cannot create its folder: " +
                        ec.message());
    }
  }
  CheckOutputFile(file, what);
}

// Atomically, as every output (a temporary renamed into place).
void WritePng(const fs::path& file, const cv::Mat& image) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw UsageError("cannot encode " + file.string());
  WriteFileAtomic(file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

cv::Mat ReadImage(const fs::path& file, const char* what, int max_side_px = 1 << 20) {
  try {
    return ReadImageFile(file, max_side_px);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("cannot use the ") + what + " " + file.string() + ": " + e.what());
  }
}

CameraParams ReadCamera(const fs::path& file) {
  const std::string text = ReadTextFile(file);
  std::vector<LoadError> errors;
  const std::optional<Json> j = ParseJsonStrict(text, &errors);
  if (!j) throw ScenarioError(file.string(), std::move(errors));
  CameraParams camera;
  JsonReader reader(file.parent_path(), &errors);
  reader.Read(*j, &camera);
  if (!errors.empty()) throw ScenarioError(file.string(), std::move(errors));
  return camera;
}

/// The camera for an image: from --camera (its size must match), else the default camera
/// with its intrinsics scaled to the image width.
CameraParams CameraForImage(const DetectOptions& o, const cv::Mat& img, bool* scaled) {
  *scaled = o.camera_file.empty();
  if (!o.camera_file.empty()) {
    CameraParams c = ReadCamera(o.camera_file);
    if (c.width_px != img.cols || c.height_px != img.rows) {
      throw UsageError("the camera in " + o.camera_file.string() + " is " +
                       std::to_string(c.width_px) + "x" + std::to_string(c.height_px) +
                       " px but the image " + o.image.string() + " is " + std::to_string(img.cols) +
                       "x" + std::to_string(img.rows) + " px");
    }
    return c;
  }
  CameraParams c;
  const double s = static_cast<double>(img.cols) / c.width_px;
  c.fx_px *= s;
  c.fy_px *= s;
  c.cx_px = (c.cx_px + 0.5) * s - 0.5;
  c.cy_px = (c.cy_px + 0.5) * s - 0.5 + 0.5 * (img.rows - c.height_px * s);
  c.width_px = img.cols;
  c.height_px = img.rows;
  return c;
}

Json DetectionToJson(const std::optional<PanelDetection>& d, const DetectorDiagnostics& diag) {
  Json j = Json::object();
  j["detected"] = d.has_value();
  j["reason"] = diag.reason;
  j["keypoints"] = diag.keypoints;
  j["matches"] = diag.matches;
  if (!d) return j;
  const Vec3 p = d->X_CP.translation();
  const Eigen::Quaterniond q(d->X_CP.linear());
  j["inliers"] = d->inliers;
  j["reprojection_rms_px"] = d->reprojection_rms_px;
  j["p_CP_C_m"] = Json::array({p.x(), p.y(), p.z()});
  j["q_CP_wxyz"] = Json::array({q.w(), q.x(), q.y(), q.z()});
  Json angles = Json::array();
  for (const auto& a : d->valve_angle_rad) angles.push_back(a ? Json(RadToDeg(*a)) : Json(nullptr));
  j["valve_angle_deg"] = angles;
  Json cov = Json::array();
  for (int r = 0; r < 6; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 6; ++c) row.push_back(d->cov_CP(r, c));
    cov.push_back(row);
  }
  j["cov_CP"] = cov;
  return j;
}

}  // namespace

int DetectCommand(const DetectOptions& options, std::ostream& out) {
  const cv::Mat image = ReadImage(options.image, "image");
  const fs::path tpl_file = options.template_file.empty()
                                ? DataDir() / "assets" / "panel_template.png"
                                : options.template_file;
  const cv::Mat tpl = ReadImage(tpl_file, "panel template", kMaxTemplateSide_px);
  bool scaled = false;
  const CameraParams camera = CameraForImage(options, image, &scaled);
  const PanelParams panel;
  if (!options.annotated_out.empty()) {
    PrepareOutput(options.annotated_out, "the annotated image");
    CheckNotAnInput(options.annotated_out, {options.image, tpl_file, options.camera_file});
  }
  std::optional<VisionPipeline> built;
  try {
    built.emplace(camera, panel, VisionParams{}, tpl);
  } catch (const std::invalid_argument& e) {
    throw UsageError("cannot use the panel template " + tpl_file.string() + ": " + e.what());
  }
  VisionPipeline& vision = *built;
  const std::optional<PanelDetection> d = vision.Analyze(image, std::nullopt);
  Json j = Json::object();
  j["image"] = options.image.string();
  j["intrinsics"] = scaled ? "default camera scaled to the image" : options.camera_file.string();
  const Json result = DetectionToJson(d, vision.detector().diagnostics());
  for (const auto& item : result.items()) {
    j[item.key()] = item.value();
  }
  if (!options.annotated_out.empty()) {
    WritePng(options.annotated_out, DrawDetection(image, d, camera, panel));
  }
  out << j.dump(2) << "\n";
  return kExitSuccess;
}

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
    throw UsageError("--at: expected a time in [0, sim.duration_s = " +
                     FormatNumber(scenario.sim.duration_s) + "] s, got " +
                     FormatNumber(options.at_s));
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
  if (scenario.camera.mode == "render")
    camera = std::make_unique<RenderedPerception>(scenario, fs::path{}, 0);
  Simulation sim(scenario, {.mode = EpisodeSpec::Mode::kReproduce, .model = &model},
                 {.perception = camera.get()});
  while (sim.time_s() + 0.5 * scenario.sim.physics_dt_s < options.at_s && sim.Step()) {
    ThrowIfInterrupted();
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
