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

std::string Sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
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

void StiffnessRange(const DmpModel& m, double* kmin, double* kmax) {
  *kmin = 1e300;
  *kmax = 0.0;
  for (const Mat6& K : m.stiffness) {
    const Vec6 ev = Eigen::SelfAdjointEigenSolver<Mat6>(K, Eigen::EigenvaluesOnly).eigenvalues();
    *kmin = std::min(*kmin, ev.minCoeff());
    *kmax = std::max(*kmax, ev.maxCoeff());
  }
}

}  // namespace

void PrintDmpReport(const DmpModel& m, const DmpReport& r, std::ostream& out) {
  const auto [dmin, dmax] =
      std::minmax_element(m.demo_durations_s.begin(), m.demo_durations_s.end());
  double kmin = 0.0, kmax = 0.0;
  StiffnessRange(m, &kmin, &kmax);
  const char* units[6] = {"m", "m", "m", "rad", "rad", "rad"};
  const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  if (dmin != m.demo_durations_s.end()) {
    out << "  durations         " << Fixed(*dmin, 2) << " .. " << Fixed(*dmax, 2)
        << " s; reproduction lasts their mean, T = " << Fixed(m.duration_s, 2) << " s\n";
  }
  out << "  movement          " << Sci(r.size_m) << " m across, turning up to "
      << Fixed(r.size_deg, 2) << " deg\n"
      << "  Gaussians         " << m.num_basis() << ", width " << m.params.basis_width
      << " spacings (variance " << Sci(m.variance_s2) << " s^2), condition number "
      << Sci(r.condition_number) << "\n"
      << "  model             orientation " << m.params.orientation << ", kp " << m.params.kp
      << ", kv " << m.kv << "\n"
      << "  stiffness         " << m.params.stiffness << ", eigenvalues in [" << Fixed(kmin, 2)
      << ", " << Fixed(kmax, 2) << "] 1/s^2\n"
      << "  attractors        up to " << Sci(r.max_attractor_distance_m) << " m and "
      << Fixed(r.max_attractor_distance_deg, 2) << " deg from the goal\n"
      << "  reproduction      RMS " << Fixed(r.fit_rms_m, 5) << " m (max " << Fixed(r.fit_max_m, 5)
      << ") and " << Fixed(r.fit_rms_deg, 3) << " deg (max " << Fixed(r.fit_max_deg, 3)
      << ") to the demonstrations' mean (dt " << r.dt_s << " s)\n"
      << "  per coordinate   ";
  for (std::size_t a = 0; a < 6; ++a) {
    out << " " << names[a] << " " << Sci(r.fit_rms[a]) << " " << units[a] << (a < 5 ? "," : "\n");
  }
  out << "  at T              " << Sci(r.end_error_m) << " m and " << Fixed(r.end_error_deg, 3)
      << " deg from the goal, moving at " << Sci(r.end_speed_m_s) << " m/s\n"
      << "  after T (to 2 T)  at most " << Sci(r.post_end_deviation_m) << " m and "
      << Fixed(r.post_end_deviation_deg, 3) << " deg from the goal\n";
}

CLI::App* AddLearnSubcommand(CLI::App* app, LearnOptions* o) {
  auto* cmd = app->add_subcommand("learn", "Learn a DMP model from demonstration CSV files");
  cmd->add_option("demos", o->demos,
                  "Demonstration CSV files (default: the scenario's demonstrations.files)");
  cmd->add_option("-o,--out", o->out_file,
                  "Model file to write (JSON); its report goes beside it (.report.json)")
      ->required();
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
  model.demo_origin = "files";
  // The check rolls the model out as the closed loop would step it: at the control rate.
  const DmpReport report = ReportOnDmp(model, 1.0 / s.sim.control_rate_hz);
  const fs::path report_file = DmpReportPath(o.out_file);
  out << "valvesim learn: " << demos.size() << " demonstrations\n";
  PrintDmpReport(model, report, out);
  const std::string problem = DmpReportProblem(model, report);
  if (!problem.empty()) {
    out << "  verdict           refused\n";
    throw UsageError("learn: refusing the model, nothing written: " + problem);
  }
  out << "  verdict           ok\n";
  SaveDmpModel(o.out_file, model,
               "learned by valvesim " VALVESIM_VERSION " from " + std::to_string(demos.size()) +
                   " demonstrations");
  WriteTextFileAtomic(report_file, DmpReportToJson(model, report).dump(2) + "\n");
  out << "  written           " << o.out_file.string() << ", " << report_file.string() << "\n";
  return kExitSuccess;
}

}  // namespace valvesim
