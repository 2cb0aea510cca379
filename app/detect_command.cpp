#include "app/detect_command.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <ostream>
#include <stdexcept>
#include <string_view>

#include "app/commands.hpp"
#include "app/image_outputs.hpp"
#include "app/input_checks.hpp"
#include "scenarios/json_archive.hpp"
#include "scenarios/output_files.hpp"
#include "scenarios/scenario_io.hpp"
#include "vision/camera_pipeline.hpp"
#include "vision/draw_detection.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;

constexpr int kMinDetectImageSide_px = 64;             // ORB's 31 px patches need room
constexpr int kMinTemplateSide_px = kMinImageSide_px;  // it is resampled anyway
constexpr double kAspectTolerance = 0.02;

std::string Printf(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

/// An image within the limits of app/input_checks.hpp (a template also within the renderer's
/// texture size), and at least min_side_px a side.
cv::Mat ReadDetectImage(const fs::path& file, const char* what, int min_side_px,
                        int max_side_px = 1 << 20) {
  const cv::Mat img = ReadImage(file, what, max_side_px);
  if (img.cols < min_side_px || img.rows < min_side_px) {
    throw UsageError(Printf("the %s %s is %d x %d px: too small, detect needs at least %d x %d px",
                            what, file.string().c_str(), img.cols, img.rows, min_side_px,
                            min_side_px));
  }
  return img;
}

// The vision and panel sections: their defaults with the overrides applied (only those two).
Scenario LoadSettings(const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const std::string_view path = std::string_view(o).substr(o.starts_with('/') ? 1 : 0);
    if (!path.starts_with("vision/") && !path.starts_with("panel/")) {
      throw UsageError("detect: --set " + o +
                       ": only vision/... and panel/... fields apply to detect (the camera "
                       "comes from --camera or the image's size)");
    }
  }
  LoadOptions load;
  load.data_dir = DataDir();
  load.overrides = overrides;
  return LoadScenarioJson(Json::object(), "the default scenario", fs::current_path(), load);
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
CameraParams CameraForImage(const DetectOptions& o, const cv::Mat& img) {
  if (!o.camera_file.empty()) {
    CameraParams c = ReadCamera(o.camera_file);
    if (c.width_px != img.cols || c.height_px != img.rows) {
      throw UsageError(Printf("the camera in %s is %d x %d px but the image %s is %d x %d px",
                              o.camera_file.string().c_str(), c.width_px, c.height_px,
                              o.image.string().c_str(), img.cols, img.rows));
    }
    return c;
  }
  return DefaultCameraForImage(img.cols, img.rows);
}

// ---- The template and its size ---------------------------------------------------------------

struct TemplateSetup {
  fs::path file;
  cv::Mat image;
  Eigen::Vector2d size_m = Eigen::Vector2d::Zero();
  std::string size_from;    // where size_m comes from
  bool panel_face = false;  // the panel's texture on the panel's face: valve angles apply
  std::string valves;       // measured, or why not
};

double Aspect(const cv::Mat& img) { return static_cast<double>(img.cols) / img.rows; }

bool SameAspect(double a, double b) { return std::abs(a / b - 1.0) <= kAspectTolerance; }

Eigen::Vector2d ParseTemplateSize(const std::string& text, const TemplateSetup& t) {
  std::vector<double> v;
  std::size_t begin = 0;
  while (v.size() < 3) {
    const std::size_t comma = text.find(',', begin);
    const std::string item = text.substr(begin, comma - begin);
    std::size_t used = 0;
    double x = std::nan("");
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
    }
    v.push_back(used == item.size() && std::isfinite(x) && x > 0.0 ? x : std::nan(""));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (v.size() > 2 || !std::isfinite(v[0]) || (v.size() == 2 && !std::isfinite(v[1]))) {
    throw UsageError("--template-size: expected W_m,H_m or W_m (metres, > 0), got '" + text + "'");
  }
  const Eigen::Vector2d size(v[0], v.size() == 2 ? v[1] : v[0] / Aspect(t.image));
  if (!SameAspect(size.x() / size.y(), Aspect(t.image))) {
    throw UsageError(
        Printf("--template-size %g,%g m (aspect %.3f) does not match the template %s, %d x %d px "
               "(aspect %.3f): it would be stretched; give %g,%.4g or the width alone",
               size.x(), size.y(), size.x() / size.y(), t.file.string().c_str(), t.image.cols,
               t.image.rows, Aspect(t.image), size.x(), size.x() / Aspect(t.image)));
  }
  return size;
}

void ChooseSize(const DetectOptions& o, const PanelParams& panel, bool panel_texture,
                TemplateSetup* t) {
  const Eigen::Vector2d face(panel.width_m, panel.height_m);
  if (!o.template_size.empty()) {
    t->size_m = ParseTemplateSize(o.template_size, *t);
    t->size_from = "--template-size";
  } else if (panel_texture || SameAspect(face.x() / face.y(), Aspect(t->image))) {
    t->size_m = face;
    t->size_from = "the panel's face (panel/width_m, panel/height_m)";
  } else {
    t->size_m = Eigen::Vector2d(face.x(), face.x() / Aspect(t->image));
    t->size_from = "the panel's width (panel/width_m) at the template's aspect ratio";
  }
  t->panel_face = panel_texture && t->size_m == face;
  if (t->panel_face) {
    t->valves = Printf("measured: the template is the panel's face texture, %zu valves",
                       panel.valves.size());
  } else if (panel_texture) {
    t->valves = Printf(
        "not measured: the template size %g x %g m differs from the panel's face "
        "%g x %g m (panel/width_m, panel/height_m), so its valve layout does not "
        "apply",
        t->size_m.x(), t->size_m.y(), face.x(), face.y());
  } else {
    t->valves = "not measured: the template " + t->file.string() +
                " is not the panel's face texture (panel/template_image = " + panel.template_image +
                "); valve angles need a panel whose valve layout is known (--set panel/...)";
  }
}

TemplateSetup ResolveTemplate(const DetectOptions& o, const PanelParams& panel) {
  TemplateSetup t;
  t.file = o.template_file.empty() ? fs::path(panel.template_image) : o.template_file;
  t.image = ReadDetectImage(t.file, "template", kMinTemplateSide_px, kMaxTemplateSide_px);
  std::error_code ec;
  const bool panel_texture =
      o.template_file.empty() || fs::equivalent(o.template_file, panel.template_image, ec);
  ChooseSize(o, panel, panel_texture, &t);
  return t;
}

// ---- Output -----------------------------------------------------------------------------------

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json MatrixJson(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (int r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

/// H_image_template and the template's outer corners in the image, from H_image_P.
void HomographyJson(const Eigen::Matrix3d& H_image_P, const TemplateSetup& t, Json* j) {
  const double W = t.size_m.x(), H = t.size_m.y();
  const double cols = t.image.cols, rows = t.image.rows;
  Eigen::Matrix3d A_P_template;  // template pixel (u, v, 1) -> (x_P, y_P, 1), as the detector
  A_P_template << W / cols, 0.0, 0.5 * W / cols - W / 2, 0.0, H / rows, 0.5 * H / rows - H / 2, 0.0,
      0.0, 1.0;
  Eigen::Matrix3d H_image_template = H_image_P * A_P_template;
  H_image_template /= H_image_template(2, 2);
  (*j)["H_image_template"] = MatrixJson(H_image_template);
  Json corners = Json::array();
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(-W / 2, -H / 2), Eigen::Vector2d(W / 2, -H / 2),
                                   Eigen::Vector2d(W / 2, H / 2), Eigen::Vector2d(-W / 2, H / 2)}) {
    const Eigen::Vector3d q = H_image_P * c.homogeneous();
    corners.push_back(Json::array({q.x() / q.z(), q.y() / q.z()}));
  }
  (*j)["template_corners_px"] = corners;
}

void DetectionJson(const std::optional<PanelDetection>& d, const DetectorDiagnostics& diag,
                   const TemplateSetup& t, Json* j) {
  (*j)["detected"] = d.has_value();
  (*j)["reason"] = DescribeCheck(diag.outcome);
  (*j)["check"] = {{"name", CheckName(diag.outcome.check)},
                   {"measured", Number(diag.outcome.measured)},
                   {"threshold", Number(diag.outcome.threshold)}};
  (*j)["keypoints"] = diag.keypoints;
  (*j)["matches"] = diag.matches;
  (*j)["inliers"] = diag.inliers;
  (*j)["refined"] = diag.refined;  // found by a second search around the first one's pose
  if (!d) return;
  const Vec3 p = d->X_CP.translation();
  const Eigen::Quaterniond q(d->X_CP.linear());
  (*j)["reprojection_rms_px"] = d->reprojection_rms_px;
  (*j)["p_CP_C_m"] = Json::array({p.x(), p.y(), p.z()});
  (*j)["q_CP_wxyz"] = Json::array({q.w(), q.x(), q.y(), q.z()});
  (*j)["cov_CP"] = MatrixJson(d->cov_CP);
  HomographyJson(diag.H_image_P, t, j);
  if (t.panel_face) {
    Json angles = Json::array();
    for (const auto& a : d->valve_angle_rad) angles.push_back(a ? Json(RadToDeg(*a)) : Json());
    (*j)["valve_angle_deg"] = angles;
  }
}

}  // namespace

CLI::App* AddDetectSubcommand(CLI::App* app, DetectOptions* o) {
  auto* cmd = app->add_subcommand(
      "detect", "Find the panel (or any planar object a template shows) in an image; print JSON");
  cmd->add_option("image", o->image, "Image file (PNG, JPEG, ...)")->required();
  cmd->add_option("--template", o->template_file,
                  "Template image (default: the panel's face texture, panel/template_image)");
  cmd->add_option("--template-size", o->template_size,
                  "The template's physical size W_m,H_m, or W_m with its aspect ratio "
                  "(default: the panel's face)");
  cmd->add_option("--camera", o->camera_file, "Camera JSON (CameraParams fields)");
  cmd->add_option("--set", o->overrides,
                  "Override a vision/... or panel/... field as in run, e.g. "
                  "--set vision/min_inliers=30");
  cmd->add_option("-o,--annotated", o->annotated_out, "Write the annotated image");
  return cmd;
}

int DetectCommand(const DetectOptions& o, std::ostream& out) {
  const Scenario settings = LoadSettings(o.overrides);
  const cv::Mat image = ReadDetectImage(o.image, "image", kMinDetectImageSide_px);
  const TemplateSetup t = ResolveTemplate(o, settings.panel);
  const CameraParams camera = CameraForImage(o, image);
  if (!o.annotated_out.empty()) {  // before the work; never over an input
    PrepareOutput(o.annotated_out, "the annotated image");
    CheckNotAnInput(o.annotated_out, {o.image, t.file, o.camera_file});
  }
  std::optional<VisionPipeline> vision;
  try {
    if (t.panel_face) {
      vision.emplace(camera, settings.panel, settings.vision, t.image);
    } else {
      // Resampled to the width the panel's face has at template_distance_m, whatever its
      // physical size: that size scales the pose, not which views are found.
      VisionParams v = settings.vision;
      v.template_distance_m *= t.size_m.x() / settings.panel.width_m;
      vision.emplace(camera, t.size_m, v, t.image);
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError("cannot use the template " + t.file.string() + ": " + e.what());
  }
  const std::optional<PanelDetection> d = vision->Analyze(image, std::nullopt);
  Json j = Json::object();
  j["image"] = o.image.string();
  j["image_size_px"] = Json::array({image.cols, image.rows});
  j["intrinsics"] =
      o.camera_file.empty() ? "default camera scaled to the image" : o.camera_file.string();
  j["template"] = {{"file", t.file.string()},
                   {"size_px", Json::array({t.image.cols, t.image.rows})},
                   {"size_m", Json::array({t.size_m.x(), t.size_m.y()})},
                   {"size_from", t.size_from}};
  DetectionJson(d, vision->detector().diagnostics(), t, &j);
  j["valve_angles"] = t.valves;
  if (!o.annotated_out.empty()) {
    WritePng(o.annotated_out, t.panel_face ? DrawDetection(image, d, camera, settings.panel)
                                           : DrawDetection(image, d, camera, t.size_m));
  }
  out << j.dump(2) << "\n";
  return kExitSuccess;
}

}  // namespace valvesim
