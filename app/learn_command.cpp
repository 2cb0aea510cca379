#include "app/learn_command.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <ostream>
#include <stdexcept>

#include "app/commands.hpp"
#include "app/interrupt.hpp"
#include "core/dmp.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/dmp_io.hpp"
#include "scenarios/output_files.hpp"
#include "scenarios/scenario_io.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;

std::string Fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// The scenario giving the parameters: the file, or the defaults, with the overrides applied.
Scenario LoadSettings(const LearnOptions& o) {
  LoadOptions load;
  load.data_dir = DataDir();
  load.overrides = o.overrides;
  if (!o.scenario.empty()) return LoadScenarioFile(o.scenario, load);
  return LoadScenarioJson(Json::object(), "the default scenario", fs::current_path(), load);
}

std::vector<Demonstration> ReadDemos(const LearnOptions& o, const Scenario& s) {
  std::vector<fs::path> files = o.demos;
  if (files.empty()) {
    for (const auto& f : s.demonstrations.files) files.emplace_back(f);
  }
  if (files.empty()) {
    throw UsageError(
        "learn: no demonstrations: give CSV files, or a --scenario whose "
        "demonstrations.files lists them");
  }
  std::vector<Demonstration> demos;
  for (const auto& f : files) demos.push_back(ReadDemonstrationCsv(f));
  return demos;
}

void PrintSummary(const DmpModel& m, const Scenario& s, const fs::path& out_file,
                  std::ostream& out) {
  const auto [dmin, dmax] =
      std::minmax_element(m.demo_durations_s.begin(), m.demo_durations_s.end());
  double kmin = 1e300, kmax = 0.0;
  for (const Mat6& K : m.stiffness) {
    const Vec6 ev = Eigen::SelfAdjointEigenSolver<Mat6>(K).eigenvalues();
    kmin = std::min(kmin, ev.minCoeff());
    kmax = std::max(kmax, ev.maxCoeff());
  }
  // The reproduction as the closed loop would step it: from the mean start, at the control rate.
  const double dt_s = 1.0 / s.sim.control_rate_hz;
  const DmpRollout r = Rollout(m, m.start, dt_s, m.duration_s);
  const double rms_m = RmsToDemoMean(m, r);
  const double end_m = (r.x.back().head<3>() - m.goal.head<3>()).norm();
  out << "valvesim learn: " << m.demo_durations_s.size() << " demonstrations -> "
      << out_file.string() << "\n"
      << "  durations         " << Fixed(*dmin, 2) << " .. " << Fixed(*dmax, 2)
      << " s; reproduction lasts their mean, " << Fixed(m.duration_s, 2) << " s\n"
      << "  Gaussians         " << m.num_basis() << " (variance " << Fixed(m.variance_s2, 3)
      << " s^2), orientation " << m.params.orientation << ", kp " << m.params.kp << ", kv " << m.kv
      << "\n"
      << "  stiffness         " << m.params.stiffness << ", eigenvalues in [" << Fixed(kmin, 2)
      << ", " << Fixed(kmax, 2) << "] 1/s^2\n"
      << "  reproduction      RMS " << Fixed(rms_m, 5) << " m to the demonstrations' mean, "
      << Fixed(end_m, 5) << " m from the goal at the end (dt " << dt_s << " s)\n";
}

}  // namespace

CLI::App* AddLearnSubcommand(CLI::App* app, LearnOptions* o) {
  auto* cmd = app->add_subcommand("learn", "Learn a DMP model from demonstration CSV files");
  cmd->add_option("demos", o->demos,
                  "Demonstration CSV files (default: the scenario's demonstrations.files)");
  cmd->add_option("-o,--out", o->out_file, "Model file to write (JSON)")->required();
  cmd->add_option("--scenario", o->scenario,
                  "Take the dmp parameters (and demonstration files) "
                  "from this scenario");
  cmd->add_option("--set", o->overrides,
                  "Override a field: json/pointer=value (repeatable), e.g. --set dmp/num_basis=25")
      ->allow_extra_args(false);  // one value per --set, so DEMOS may follow it
  return cmd;
}

int LearnCommand(const LearnOptions& o, std::ostream& out) {
  const Scenario s = LoadSettings(o);
  CheckOutputFile(o.out_file, "the model file");  // before any work (OutputError, exit 2)
  std::vector<fs::path> inputs = o.demos;
  inputs.push_back(o.scenario);
  for (const auto& f : s.demonstrations.files) inputs.emplace_back(f);
  CheckNotAnInput(o.out_file, inputs);
  const std::vector<Demonstration> demos = ReadDemos(o, s);
  DmpModel model;
  try {
    model = LearnDmp(demos, s.dmp);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("learn: ") + e.what());
  }
  ThrowIfInterrupted();
  SaveDmpModel(o.out_file, model,
               "learned by valvesim " VALVESIM_VERSION " from " + std::to_string(demos.size()) +
                   " demonstrations");
  PrintSummary(model, s, o.out_file, out);
  return kExitSuccess;
}

}  // namespace valvesim
