#pragma once
// The camera subcommands: `template` (generate the panel face texture) and `render` (what the
// camera sees in a scenario at a time); `detect` is in app/detect_command.hpp. Each returns an
// exit code of app/commands.hpp; bad input throws UsageError or ScenarioError naming the file
// (exit 2).
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace valvesim {

/// `template --width`: at least 64 px (the smallest face the generator draws), at most
/// kMaxTemplateSide_px (app/input_checks.hpp).
inline constexpr int kMinTemplateWidth_px = 64;

struct TemplateOptions {
  std::filesystem::path out_file = "assets/panel_template.png";
  std::filesystem::path scenario;  // empty: the default panel geometry
  int width_px = 800;
};
int TemplateCommand(const TemplateOptions& options, std::ostream& out);

struct RenderOptions {
  std::filesystem::path scenario;  // required
  std::filesystem::path out_file = "frame.png";
  double at_s = 0.0;                   // simulated time of the frame
  std::vector<std::string> overrides;  // --set path=value
  bool annotate = false;  // draw the detection, the simulated time and the task phase on it
};
/// Plays the episode `valvesim run` would (same model, perception, seed) up to `at_s` and
/// writes the camera's last frame there (with the scenario's image noise and blur; if annotate,
/// with the detection of that moment, the frame's time and the task phase drawn) as PNG: the
/// frame `run` saves for that camera tick. Before the first tick, or with camera.mode other than
/// "render", the scene at `at_s` rendered afresh.
int RenderCommand(const RenderOptions& options, std::ostream& out);

}  // namespace valvesim
