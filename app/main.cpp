// valvesim: the command-line interface. Parses arguments (CLI11), dispatches to app/commands,
// and maps errors to exit codes: 0 success, 1 task failed, 2 bad input, 3 internal error.
#include <CLI/CLI.hpp>
#include <iostream>

#include "app/commands.hpp"
#include "app/detect_command.hpp"
#include "app/learn_command.hpp"
#include "app/vision_commands.hpp"
#include "scenarios/scenario_io.hpp"

int main(int argc, char** argv) {
  using namespace valvesim;
  CLI::App app{"valvesim: deterministic batch simulator of learned AUV valve turning"};
  app.set_version_flag("--version", std::string("valvesim ") + VALVESIM_VERSION);
  app.require_subcommand(1);

  RunOptions run;
  std::string seed_text;
  auto* run_cmd = app.add_subcommand("run", "Run a scenario and write its outputs");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (default: scenarios/nominal.json)");
  run_cmd->add_option("-o,--out", run.out_dir, "Output folder")->capture_default_str();
  run_cmd->add_option("--seed", run.seed, "Override the scenario's seed");
  run_cmd->add_option("--set", run.overrides,
                      "Override a field: json/pointer=value (repeatable), e.g. "
                      "--set vehicle/mass_kg=100 --set camera/mode=model");
  run_cmd->add_flag("!--no-progress", run.progress, "No progress line on stderr");

  DemosOptions demos;
  auto* demos_cmd = app.add_subcommand("demos", "Record demonstrations with the simulated pilot");
  demos_cmd->add_option("scenario", demos.scenario, "Scenario file")->required();
  demos_cmd->add_option("-o,--out", demos.out_dir, "Output folder")->capture_default_str();
  demos_cmd->add_option("-n,--count", demos.count, "How many")->capture_default_str();
  demos_cmd->add_option("--seed", demos.seed, "Override the scenario's seed");
  demos_cmd->add_flag("--traces", demos.traces, "Also write each episode's trajectory and events");
  demos_cmd->add_option("--set", demos.overrides, "Override a field as in run");

  std::vector<std::filesystem::path> validate_files;
  std::vector<std::string> validate_overrides;
  auto* validate_cmd = app.add_subcommand("validate", "Check scenario files; print ok or every error");
  validate_cmd->add_option("scenarios", validate_files, "Scenario files")->required();
  validate_cmd->add_option("--set", validate_overrides, "Override a field as in run");

  std::filesystem::path schema_out;
  auto* schema_cmd = app.add_subcommand("schema", "Print the JSON Schema of the scenario format");
  schema_cmd->add_option("-o,--out", schema_out, "Write it to this file instead");

  TemplateOptions template_opts;
  auto* template_cmd = app.add_subcommand("template", "Generate the panel face texture (PNG)");
  template_cmd->add_option("-o,--out", template_opts.out_file, "Output PNG")->capture_default_str();
  template_cmd->add_option("--scenario", template_opts.scenario, "Panel geometry from this scenario");
  template_cmd->add_option("--width", template_opts.width_px, "Width, px")->capture_default_str();

  RenderOptions render_opts;
  auto* render_cmd = app.add_subcommand("render", "Write what the camera sees in a scenario (PNG)");
  render_cmd->add_option("scenario", render_opts.scenario, "Scenario file")->required();
  render_cmd->add_option("-o,--out", render_opts.out_file, "Output PNG")->capture_default_str();
  render_cmd->add_option("--at", render_opts.at_s, "Simulated time of the frame, s")
      ->capture_default_str();
  render_cmd->add_option("--set", render_opts.overrides, "Override a field as in run");
  render_cmd->add_flag("--annotate", render_opts.annotate, "Draw the detection on the frame");

  DetectOptions detect_opts;
  auto* detect_cmd = AddDetectSubcommand(&app, &detect_opts);

  LearnOptions learn_opts;
  auto* learn_cmd = AddLearnSubcommand(&app, &learn_opts);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitSuccess : kExitBadInput;
  }

  try {
    if (*run_cmd) return RunCommand(run, std::cout);
    if (*demos_cmd) return DemosCommand(demos, std::cout);
    if (*validate_cmd) return ValidateCommand(validate_files, validate_overrides, std::cout);
    if (*schema_cmd) return SchemaCommand(schema_out, std::cout);
    if (*learn_cmd) return LearnCommand(learn_opts, std::cout);
    if (*template_cmd) return TemplateCommand(template_opts, std::cout);
    if (*render_cmd) return RenderCommand(render_opts, std::cout);
    if (*detect_cmd) return DetectCommand(detect_opts, std::cout);
  } catch (const ScenarioError& e) {
    std::cerr << "valvesim: bad input:\n" << e.what() << "\n";
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << "valvesim: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "valvesim: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
