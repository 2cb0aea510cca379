// valvesim: the command-line interface. Parses arguments (CLI11), dispatches to app/commands,
// and maps errors to exit codes: 0 success, 1 task failed, 2 bad input (the input, the file
// system or the machine: a message says what, where and what to do), 3 internal error (a
// genuine bug), 128 + N stopped by signal N with nothing published (app/interrupt.hpp).
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "app/bag_commands.hpp"
#include "app/commands.hpp"
#include "app/detect_command.hpp"
#include "app/input_checks.hpp"
#include "app/interrupt.hpp"
#include "app/learn_command.hpp"
#include "app/rollout_command.hpp"
#include "app/vision_commands.hpp"
#include "scenarios/output_files.hpp"
#include "scenarios/scenario_io.hpp"

int main(int argc, char** argv) {
  using namespace valvesim;
  CLI::App app{"valvesim: deterministic batch simulator of learned AUV valve turning"};
  app.set_version_flag("--version", std::string("valvesim ") + VALVESIM_VERSION);
  app.require_subcommand(1);

  InstallInterruptHandlers();
  RunOptions run;
  std::string run_seed, demos_seed;
  auto* run_cmd = app.add_subcommand("run", "Run a scenario and write its outputs");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (default: scenarios/nominal.json)");
  run_cmd->add_option("-o,--out", run.out_dir, "Output folder")->capture_default_str();
  run_cmd->add_option("--seed", run_seed, "Override the scenario's seed (0 .. 2^64 - 1)");
  run_cmd->add_option("--set", run.overrides,
                      "Override a field: json/pointer=value (repeatable), e.g. "
                      "--set vehicle/mass_kg=100 --set camera/mode=model");
  run_cmd->add_flag("!--no-progress", run.progress, "No progress line on stderr");
  run_cmd->add_option("--model", run.model,
                      "Reproduce this saved model (valvesim learn) instead of learning");
  run_cmd->add_option("--bag", run.bag,
                      "Also write the run as a ROS bag FILE (/tf, poses, joints, camera, events)");
  run_cmd
      ->add_option("--mode", run.mode,
                   "reproduce: learn (or load) the DMP and run the intervention; passive: no "
                   "controller, the vehicle's dynamics, sensors and navigation only")
      ->transform(CLI::CheckedTransformer(std::map<std::string, RunOptions::Mode>{
          {"reproduce", RunOptions::Mode::kReproduce}, {"passive", RunOptions::Mode::kPassive}}))
      ->default_str("reproduce");

  DemosOptions demos;
  auto* demos_cmd = app.add_subcommand("demos", "Record demonstrations with the simulated pilot");
  demos_cmd->add_option("scenario", demos.scenario, "Scenario file")->required();
  demos_cmd->add_option("-o,--out", demos.out_dir, "Output folder")->capture_default_str();
  demos_cmd->add_option("-n,--count", demos.count, "How many")->capture_default_str();
  demos_cmd->add_option("--seed", demos_seed, "Override the scenario's seed (0 .. 2^64 - 1)");
  demos_cmd->add_flag("--traces", demos.traces, "Also write each episode's trajectory and events");
  demos_cmd->add_option("--set", demos.overrides, "Override a field as in run");

  std::vector<std::filesystem::path> validate_files;
  std::vector<std::string> validate_overrides;
  auto* validate_cmd =
      app.add_subcommand("validate", "Check scenario files; print ok or every error");
  validate_cmd->add_option("scenarios", validate_files, "Scenario files")->required();
  validate_cmd->add_option("--set", validate_overrides, "Override a field as in run");
  std::filesystem::path validate_sets_file;
  validate_cmd->add_option("--sets-file", validate_sets_file,
                           "Check many sets of overrides: one JSON array of \"pointer=value\" "
                           "strings per line");

  std::filesystem::path schema_out;
  auto* schema_cmd = app.add_subcommand("schema", "Print the JSON Schema of the scenario format");
  schema_cmd->add_option("-o,--out", schema_out, "Write it to this file instead");

  TemplateOptions template_opts;
  auto* template_cmd = app.add_subcommand("template", "Generate the panel face texture (PNG)");
  template_cmd->add_option("-o,--out", template_opts.out_file, "Output PNG")->capture_default_str();
  template_cmd->add_option("--scenario", template_opts.scenario,
                           "Panel geometry from this scenario");
  template_cmd->add_option("--width", template_opts.width_px, "Width, px")->capture_default_str();

  RenderOptions render_opts;
  auto* render_cmd = app.add_subcommand("render", "Write what the camera sees in a scenario (PNG)");
  render_cmd->add_option("scenario", render_opts.scenario, "Scenario file")->required();
  render_cmd->add_option("-o,--out", render_opts.out_file, "Output PNG")->capture_default_str();
  render_cmd->add_option("--at", render_opts.at_s, "Simulated time of the frame, s")
      ->capture_default_str();
  render_cmd->add_option("--set", render_opts.overrides, "Override a field as in run");
  render_cmd->add_flag("--annotate", render_opts.annotate,
                       "Draw the detection, the simulated time and the task phase on the frame");

  DetectOptions detect_opts;
  auto* detect_cmd = AddDetectSubcommand(&app, &detect_opts);

  LearnOptions learn_opts;
  auto* learn_cmd = AddLearnSubcommand(&app, &learn_opts);
  RolloutOptions rollout_opts;
  auto* rollout_cmd = AddRolloutSubcommand(&app, &rollout_opts);
  DemosFromBagOptions bag_demos;
  auto* bag_demos_cmd = app.add_subcommand(
      "demos-from-bag", "Demonstration CSVs from ROS bags (the pose of E in V on a topic)");
  bag_demos_cmd->add_option("bags", bag_demos.bags, "Bag files, one demonstration each")
      ->required();
  bag_demos_cmd->add_option("--topic", bag_demos.topic, "geometry_msgs/PoseStamped topic, frame V")
      ->capture_default_str();
  bag_demos_cmd->add_option("-o,--out", bag_demos.out_dir, "Output folder")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitSuccess : kExitBadInput;
  }

  try {
    if (schema_cmd->count("--out") > 0 && schema_out.empty()) {
      throw UsageError("schema -o: the output path is empty; give a file name");
    }
    if (run_cmd->count("--seed") > 0) run.seed = ParseSeed(run_seed);
    if (demos_cmd->count("--seed") > 0) demos.seed = ParseSeed(demos_seed);
    int rc = kExitInternal;
    if (*run_cmd) rc = RunCommand(run, std::cout);
    if (*demos_cmd) rc = DemosCommand(demos, std::cout);
    if (*validate_cmd && !validate_sets_file.empty()) {
      rc = ValidateOverrideSets(validate_files, validate_overrides, validate_sets_file, std::cout);
    } else if (*validate_cmd) {
      rc = ValidateCommand(validate_files, validate_overrides, std::cout);
    }
    if (*schema_cmd) rc = SchemaCommand(schema_out, std::cout);
    if (*learn_cmd) rc = LearnCommand(learn_opts, std::cout);
    if (*rollout_cmd) rc = RolloutCommand(rollout_opts, std::cout);
    if (*template_cmd) rc = TemplateCommand(template_opts, std::cout);
    if (*render_cmd) rc = RenderCommand(render_opts, std::cout);
    if (*detect_cmd) rc = DetectCommand(detect_opts, std::cout);
    if (*bag_demos_cmd) rc = DemosFromBagCommand(bag_demos, std::cout);
    // A signal that arrived while the outputs were being published: they are complete, but
    // the command was asked to stop.
    if (const int sig = InterruptSignal(); sig != 0) {
      std::cerr << "valvesim: " << Interrupted(sig).what()
                << " at the end; what it wrote is complete\n";
      return 128 + sig;
    }
    return rc;
  } catch (const ScenarioError& e) {
    std::cerr << "valvesim: bad input:\n" << e.what() << "\n";
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << "valvesim: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const OutputError& e) {
    std::cerr << "valvesim: output error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const EnvironmentError& e) {
    std::cerr << "valvesim: environment: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const Interrupted& e) {
    std::cerr << "valvesim: " << e.what()
              << "; nothing was published (an earlier result is "
                 "untouched)\n";
    return 128 + e.signal_number();
  } catch (const std::exception& e) {
    std::cerr << "valvesim: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}
