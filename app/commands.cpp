#include "app/commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <set>
#include <sstream>

#include "app/atomic_file.hpp"
#include "app/bag_export.hpp"
#include "app/camera_outputs.hpp"
#include "app/episodes.hpp"
#include "app/input_checks.hpp"
#include "app/interrupt.hpp"
#include "app/progress.hpp"
#include "app/rendered_perception.hpp"
#include "app/run_outputs.hpp"
#include "app/staged_folder.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/dmp_io.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/simulation.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;

class SteadyClock final : public WallClock {
 public:
  double Seconds() override {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

LoadOptions MakeLoadOptions(const std::vector<std::string>& overrides,
                            std::optional<std::uint64_t> seed) {
  LoadOptions o;
  o.data_dir = DataDir();
  o.overrides = overrides;
  if (seed) {
    o.override_seed = true;
    o.seed = *seed;
  }
  return o;
}

// Fixed-point with `digits` decimals ("-" when absent), for the one-screen summary.
std::string Fixed(const std::optional<double>& v, int digits, double scale = 1.0) {
  if (!v) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, *v * scale);
  return buffer;
}

void PrintSummary(const RunSummary& s, const TimingReport& t, const fs::path& dir,
                  std::ostream& out) {
  out << "valvesim: " << (s.success ? "SUCCESS" : "FAILED") << " (" << s.outcome << ": " << s.reason
      << ")\n"
      << "  sim time          " << Fixed(s.sim_time_s, 3) << " s in " << Fixed(t.wall_s, 2)
      << " s wall (loop real-time factor " << Fixed(t.sim_s / std::max(t.loop_s, 1e-9), 1) << ")\n"
      << "  time to grasp     " << Fixed(s.time_to_grasp_s, 2) << " s\n"
      << "  grasp error       " << Fixed(s.grasp_position_error_m, 1, 1000.0) << " mm, "
      << Fixed(s.grasp_orientation_error_deg, 2) << " deg\n"
      << "  valve turned      " << Fixed(s.valve_turned_deg, 1) << " deg\n"
      << "  RMS to demos      " << Fixed(s.rms_to_demo_mean_m, 1, 1000.0) << " mm\n"
      << "  detection rate    " << Fixed(s.detection_rate, 1, 100.0) << " % of camera frames\n"
      << "  vehicle excursion " << Fixed(s.vehicle_excursion_m, 3) << " m\n"
      << "  outputs in        " << dir.string() << "\n";
}

}  // namespace

std::uint64_t ParseSeed(const std::string& text, const std::string& option) {
  const bool digits = !text.empty() && text.size() <= 20 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  std::uint64_t value = 0;
  bool fits = digits;
  for (std::size_t i = 0; fits && i < text.size(); ++i) {
    const std::uint64_t d = static_cast<std::uint64_t>(text[i] - '0');
    fits = value <= (UINT64_MAX - d) / 10;
    value = value * 10 + d;
  }
  if (!fits) {
    throw UsageError(option + ": expected an integer in [0, 18446744073709551615], got \"" +
                     text.substr(0, 40) + "\"");
  }
  return value;
}

fs::path DataDir() {
  if (const char* env = std::getenv("VALVESIM_DATA_DIR"); env && *env) return fs::path(env);
  // Installed (cmake --install): the data beside the executable, <prefix>/share/valvesim for
  // <prefix>/bin/valvesim, recognised by its schema.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        (exe.parent_path() / VALVESIM_DATA_DIR_FROM_BINDIR).lexically_normal();
    if (fs::is_regular_file(installed / "scenarios" / kScenarioSchemaFileName, ec)) {
      return installed;
    }
  }
  return fs::path(VALVESIM_SOURCE_DIR);  // the build tree: the sources' own data
}

namespace {

// Writes the model (learned or loaded) and the pilot's demonstrations recorded now beside the
// results.
void WriteModelOutputs(const fs::path& dir, const DmpModel& model, const ModelSource& source) {
  SaveDmpModel(dir / "model.json", model, "the model valvesim run reproduced");
  if (source.recorded.empty()) return;
  fs::create_directories(dir / "demos");
  for (std::size_t k = 0; k < source.recorded.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "demo_%02zu.csv", k);
    WriteDemonstrationCsv(dir / "demos" / name, source.recorded[k].demonstration);
  }
}

// --bag FILE is written beside the output folder, never in it (the folder is replaced as a
// whole) nor over the scenario.
void CheckBagOutside(const fs::path& bag, const fs::path& out_dir, const fs::path& scenario) {
  const fs::path folder = fs::weakly_canonical(fs::absolute(out_dir));
  const fs::path parent = fs::weakly_canonical(fs::absolute(bag)).parent_path();
  const auto [end, _] = std::mismatch(folder.begin(), folder.end(), parent.begin(), parent.end());
  if (end == folder.end()) {
    throw UsageError("--bag: " + bag.string() + " is inside the output folder " + out_dir.string() +
                     ", which is replaced as a whole; write it elsewhere");
  }
  CheckOutputFile(bag, "the bag (--bag)");
  CheckNotAnInput(bag, {scenario});
}

Json VisionTimingJson(const RenderedPerception* perception) {
  Json j = Json::object();
  if (!perception) return j;
  const VisionTimings& t = perception->timings();
  for (int i = 0; i < kNumVisionStages; ++i) {
    j[VisionStageName(static_cast<VisionStage>(i))] = t.seconds[static_cast<std::size_t>(i)];
  }
  j["frames"] = t.frames;
  j["tracked_frames"] = t.tracked_frames;
  j["full_frame_searches"] = t.full_frame_searches;
  j["region_renders"] = t.region_renders;
  return j;
}

// Runs the simulation to its end, with the progress line on a terminal; the camera's frames to
// `camera_outputs` and `bag` (when there is a rendered camera; bag may be null).
void StepToTheEnd(Simulation* sim, const Scenario& scenario, const DmpModel* model,
                  RenderedPerception* camera, CameraOutputs* camera_outputs, BagExport* bag,
                  bool show_progress, WallClock* clock) {
  const std::int64_t report_every =
      std::max<std::int64_t>(1, std::llround(1.0 / scenario.sim.physics_dt_s));
  const double expected_s = ExpectedEpisodeSeconds(scenario, model);
  const double t_loop = clock->Seconds();
  std::size_t width = 0;
  for (bool more = true; more;) {
    more = sim->Step();
    const char* phase = PhaseLabel(sim->last_command(), model == nullptr);
    // A frame taken on this step is of the state at its record's time.
    if (camera) camera_outputs->AfterStep(camera, sim->record().t_s, phase);
    if (camera && bag) bag->AfterStep(camera, sim->record().t_s);
    ThrowIfInterrupted();
    if (more && show_progress && sim->step_index() % report_every == 0) {
      const std::string line = ProgressLine(sim->time_s(), expected_s, scenario.sim.duration_s,
                                            phase, clock->Seconds() - t_loop);
      width = std::max(width, line.size());
      std::fprintf(stderr, "\r%-*s", static_cast<int>(width), line.c_str());
    }
  }
  if (show_progress) std::fprintf(stderr, "\r%*s\r", static_cast<int>(width), "");
}

}  // namespace

int RunCommand(const RunOptions& options, std::ostream& out) {
  SteadyClock clock;
  const double t_start = clock.Seconds();
  const bool passive = options.mode == RunOptions::Mode::kPassive;
  if (passive && !options.model.empty()) {
    throw UsageError("--model: a passive episode (--mode passive) reproduces no model");
  }
  const fs::path file =
      options.scenario.empty() ? DataDir() / "scenarios" / "nominal.json" : options.scenario;
  Scenario scenario = LoadSimulatedScenario(file, MakeLoadOptions(options.overrides, options.seed));
  if (!options.model.empty()) scenario.dmp.model = options.model.lexically_normal().string();
  // Everything the run would fail on later is checked before any work (as validate does).
  CheckScenarioInputs(scenario, file.string(),
                      {.demonstrations = !passive, .camera = RendersCamera(scenario)});
  if (RendersCamera(scenario)) CheckRenderingAvailable(scenario);
  // The outputs go to a staging folder, published as a whole at the end.
  if (!options.bag.empty()) CheckBagOutside(options.bag, options.out_dir, file);
  StagedFolder folder(options.out_dir, IsRunOutputName);
  const fs::path& dir = folder.path();

  ModelSource source;
  std::optional<DmpModel> model;
  if (passive) {
    source.kind = "none";
  } else {
    model = ObtainModel(scenario, std::cerr, &source);
  }
  const double t_learned = clock.Seconds();

  RunRecorder recorder(dir, scenario.output.trajectory_csv);
  const auto perception = MakePerception(scenario, &clock);
  auto* camera = dynamic_cast<RenderedPerception*>(perception.get());
  CameraOutputs camera_outputs(scenario, dir);
  camera_outputs.MeasureWith(&clock);
  std::optional<BagExport> bag;
  if (!options.bag.empty()) bag.emplace(options.bag, scenario, &recorder);
  // Frames that no video, saved frame or bag keeps need only what vision reads of them, and
  // of the handles only the task's valve (navigation reads no other).
  if (camera && !camera_outputs.active() && !bag) {
    camera->RenderOnlyWhatVisionReads(true);
    camera->MeasureOnlyValve(scenario.task.valve_index);
  }
  RunObserver* observer = bag ? static_cast<RunObserver*>(&*bag) : &recorder;
  const EpisodeSpec episode{
      .mode = passive ? EpisodeSpec::Mode::kPassive : EpisodeSpec::Mode::kReproduce,
      .model = model ? &*model : nullptr};
  Simulation sim(scenario, episode,
                 {.observer = observer, .clock = &clock, .perception = perception.get()});
  const double t_loop = clock.Seconds();
  StepToTheEnd(&sim, scenario, episode.model, camera, &camera_outputs, bag ? &*bag : nullptr,
               options.progress && ::isatty(STDERR_FILENO), &clock);
  const RunSummary& summary = sim.summary();

  TimingReport timing;
  timing.wall_s = clock.Seconds() - t_start;
  timing.setup_s = t_loop - t_learned;
  timing.learning_s = t_learned - t_start;
  timing.sim_s = summary.sim_time_s;
  timing.loop_s = clock.Seconds() - t_loop;
  timing.stage_seconds = sim.stage_seconds();

  Json metrics = SummaryToJson(summary);
  metrics["perception"] = scenario.camera.mode;
  metrics["demonstrations"] = source.demonstrations;
  metrics["demonstration_source"] = source.kind;
  Json timing_json = TimingToJson(timing);
  timing_json["vision_stages"] = VisionTimingJson(camera);
  if (camera_outputs.active()) timing_json["camera_outputs_s"] = camera_outputs.seconds();

  // Every file into the staging folder, then the folder into place in one rename.
  recorder.Commit();
  camera_outputs.Commit();
  if (bag) bag->Finish();
  if (model) WriteModelOutputs(dir, *model, source);
  WriteFileAtomic(dir / "scenario.resolved.json", ScenarioToJson(scenario).dump(2) + "\n");
  WriteFileAtomic(dir / "metrics.json", metrics.dump(2) + "\n");
  WriteFileAtomic(dir / "timing.json", timing_json.dump(2) + "\n");
  ThrowIfInterrupted();
  folder.Publish();
  if (bag) bag->Publish();
  PrintSummary(summary, timing, options.out_dir, out);
  return summary.success ? kExitSuccess : kExitTaskFailed;
}

int DemosCommand(const DemosOptions& options, std::ostream& out) {
  if (options.count < 1 || options.count > kMaxDemosCount) {
    throw UsageError("-n: expected a count in [1, " + std::to_string(kMaxDemosCount) +
                     "] (each is a whole simulated episode), got " + std::to_string(options.count));
  }
  const Scenario scenario =
      LoadSimulatedScenario(options.scenario, MakeLoadOptions(options.overrides, options.seed));
  if (RendersCamera(scenario)) {
    CheckScenarioInputs(scenario, options.scenario.string(),
                        {.demonstrations = false, .camera = true});
    CheckRenderingAvailable(scenario);
  }
  StagedFolder folder(options.out_dir, IsDemosOutputName);
  const fs::path& dir = folder.path();
  const std::vector<DemoRecord> records =
      RecordDemonstrations(scenario, options.count, out, options.traces ? dir : fs::path());
  Json report = Json::array();
  bool all_ok = true;
  for (std::size_t k = 0; k < records.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "demo_%02zu.csv", k);
    const DemoRecord& r = records[k];
    if (r.summary.success) WriteDemonstrationCsv(dir / name, r.demonstration);
    all_ok = all_ok && r.summary.success;
    Json entry = SummaryToJson(r.summary);
    entry["file"] = r.summary.success ? Json(name) : Json(nullptr);
    entry["samples"] = r.demonstration.size();
    report.push_back(entry);
  }
  WriteFileAtomic(dir / "demos.json", report.dump(2) + "\n");
  ThrowIfInterrupted();
  folder.Publish();
  out << "valvesim: " << records.size() << " demonstrations in " << options.out_dir.string()
      << "\n";
  return all_ok ? kExitSuccess : kExitTaskFailed;
}

int ValidateCommand(const std::vector<fs::path>& files, const std::vector<std::string>& overrides,
                    std::ostream& out) {
  int rc = kExitSuccess;
  for (const auto& file : files) {
    try {
      const Scenario s = LoadSimulatedScenario(file, MakeLoadOptions(overrides, std::nullopt));
      CheckScenarioInputs(s, file.string(), {.camera = RendersCamera(s)});
      out << file.string() << ": ok\n";
    } catch (const ScenarioError& e) {
      out << e.what() << "\n";
      rc = kExitBadInput;
    }
  }
  return rc;
}

int ValidateOverrideSets(const std::vector<fs::path>& files,
                         const std::vector<std::string>& overrides, const fs::path& sets_file,
                         std::ostream& out) {
  std::istringstream lines(ReadTextFile(sets_file));
  int rc = kExitSuccess;
  int count = 0;
  std::set<std::string> inputs_checked;
  std::string line;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = sets_file.string() + ":" + std::to_string(n) + ": ";
    std::vector<std::string> sets = overrides;
    Json j;
    try {
      j = Json::parse(line);
    } catch (const Json::exception&) {
      j = nullptr;
    }
    const auto is_string = [](const Json& s) { return s.is_string(); };
    if (!j.is_array() || !std::all_of(j.begin(), j.end(), is_string)) {
      throw UsageError(where + "expected a JSON array of \"pointer=value\" strings");
    }
    for (const Json& s : j) sets.push_back(s.get<std::string>());
    ++count;
    for (const auto& file : files) {
      try {
        // As validate (and run) check: the fields, the initial state, then the files it names;
        // the files' checks (a DMP learned, a template's features) once per distinct set of the
        // overrides that can change them.
        const Scenario scenario = LoadSimulatedScenario(file, MakeLoadOptions(sets, std::nullopt));
        std::string key = file.string();
        for (const std::string& set : sets) {
          const std::string_view pointer = std::string_view(set).substr(set.starts_with('/'));
          for (const char* section : {"demonstrations", "dmp", "panel", "camera", "vision"}) {
            if (pointer.starts_with(section)) key += "\n" + set;
          }
        }
        if (inputs_checked.insert(key).second) {
          CheckScenarioInputs(scenario, file.string(), {.camera = RendersCamera(scenario)});
        }
      } catch (const ScenarioError& e) {
        std::istringstream message(e.what());
        for (std::string m; std::getline(message, m);) out << where << m << "\n";
        rc = kExitBadInput;
      }
    }
  }
  if (rc == kExitSuccess) out << sets_file.string() << ": ok (" << count << " override sets)\n";
  return rc;
}

int SchemaCommand(const fs::path& out_file, std::ostream& out) {
  const std::string text = ScenarioJsonSchema().dump(2) + "\n";
  if (out_file.empty()) {
    out << text;
  } else {
    WriteFileAtomic(out_file, text);  // OutputError (exit 2) for a folder, missing folder, ...
  }
  return kExitSuccess;
}

}  // namespace valvesim
