#pragma once
// The camera and vision subcommands: `template` (generate the panel face texture), `render`
// (what the camera sees in a scenario at a time) and `detect` (the vision pipeline on any
// image file). Each returns an exit code of app/commands.hpp; bad input throws UsageError or
// ScenarioError naming the file (exit 2).
#include <filesystem>
#include <iosfwd>
#include <optional>

namespace valvesim {

struct TemplateOptions {
  std::filesystem::path out_file = "assets/panel_template.png";
  std::filesystem::path scenario;  // empty: the default panel geometry
  int width_px = 800;
};
int TemplateCommand(const TemplateOptions& options, std::ostream& out);

}  // namespace valvesim
