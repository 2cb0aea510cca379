#pragma once
// `valvesim detect IMAGE [--template PNG] [--template-size W_m[,H_m]] [--camera JSON]
//  [--set vision/...=V] [--set panel/...=V] [-o annotated.png]`: the vision pipeline on any
// image file (rendered or a photograph), printed as JSON.
//
// The template: by default the panel's face texture (panel/template_image); --template any
// image of a planar object, e.g. a photograph of it. It covers a face of --template-size
// (width, height in m; the width alone takes the height from the template's aspect ratio),
// which must have the template's aspect ratio (within 2 %). Without --template-size: the
// panel's face for the panel's texture (or a template of the same aspect), else the panel's
// width at the template's aspect ratio, never a stretched template. The JSON says which.
// The size scales the pose only: any template is resampled to the width the panel's face
// has at vision.template_distance_m, so the same views are found whatever size is given.
//
// Valve angles are measured only when the template is the panel's face texture and its size
// the panel's face, whose valve layout is known (the panel section, --set panel/...);
// otherwise "valve_angles" says why they are absent.
//
// The JSON: the image and template used; "detected"; "reason" (the check that decided, with
// the value it measured and its threshold, vision/detector_checks.hpp) and "check" (its name,
// measured value, threshold); counts; when detected, the pose X_CP (p_CP_C_m, q_CP_wxyz, its
// covariance), the homography H_image_template (template pixel -> image pixel, pixel centres
// at integers, H(2,2) = 1) and template_corners_px (the template's outer corners in the
// image: top-left, top-right, bottom-right, bottom-left), and the valve angles.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace valvesim {

struct DetectOptions {
  std::filesystem::path image;          // required: any image file (rendered or a photograph)
  std::filesystem::path template_file;  // empty: the panel's face texture (panel/template_image)
  std::string template_size;            // "W_m,H_m" or "W_m"; empty: see the header comment
  std::filesystem::path camera_file;    // JSON object with CameraParams fields; empty: the
                                        // default camera, intrinsics scaled to the image size
  std::vector<std::string> overrides;   // --set vision/...=V or panel/...=V
  std::filesystem::path annotated_out;  // optional: write the annotated image here
};

/// Registers the `detect` subcommand on `app`, filling `options`; returns the subcommand.
CLI::App* AddDetectSubcommand(CLI::App* app, DetectOptions* options);

/// Runs it: prints the JSON on `out`; exit 0 whether or not the template is found (see
/// "detected"). Bad input (a missing, corrupt or too small image or template, a malformed
/// --template-size or one that contradicts the template's aspect ratio, an invalid --set, a
/// --camera file of another size) throws UsageError or ScenarioError naming it (exit 2).
int DetectCommand(const DetectOptions& options, std::ostream& out);

}  // namespace valvesim
