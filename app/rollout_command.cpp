#include "app/rollout_command.hpp"

#include <charconv>
#include <cmath>
#include <ostream>
#include <vector>

#include "app/commands.hpp"
#include "app/learn_command.hpp"
#include "core/dmp.hpp"
#include "core/dmp_report.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/dmp_io.hpp"
#include "scenarios/output_files.hpp"

namespace valvesim {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxSamples = 1e7;

// "x,y,z,roll,pitch,yaw" -> the pose; throws UsageError saying what was expected.
Vec6 ParsePose(const std::string& text) {
  const std::string expected =
      "rollout: --from expects 6 numbers x,y,z,roll,pitch,yaw (m, rad) separated by commas, "
      "got \"" +
      text + "\"";
  Vec6 x;
  std::size_t begin = 0;
  for (int i = 0; i < 6; ++i) {
    const std::size_t end = i < 5 ? text.find(',', begin) : text.size();
    if (end == std::string::npos) throw UsageError(expected);
    std::string field = text.substr(begin, end - begin);
    field.erase(0, field.find_first_not_of(' '));
    field.erase(field.find_last_not_of(' ') + 1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (field.empty() || ec != std::errc() || ptr != field.data() + field.size() ||
        !std::isfinite(v)) {
      throw UsageError(expected);
    }
    x[i] = v;
    begin = end + 1;
  }
  return x;
}

void CheckOptions(const RolloutOptions& o, double duration_s) {
  if (!(o.dt_s > 0.0) || !std::isfinite(o.dt_s)) {
    throw UsageError("rollout: --dt must be a number > 0 (s), got " + std::to_string(o.dt_s));
  }
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw UsageError("rollout: --duration must be a number > 0 (s), got " +
                     std::to_string(duration_s));
  }
  if (duration_s < o.dt_s) {
    throw UsageError("rollout: --duration must be at least --dt (" + std::to_string(o.dt_s) +
                     " s), got " + std::to_string(duration_s));
  }
  if (duration_s / o.dt_s > kMaxSamples) {
    throw UsageError(
        "rollout: --duration / --dt asks for more than 10^7 samples; use a larger "
        "--dt");
  }
  const fs::path folder = o.out_file.parent_path();
  if (!folder.empty() && !fs::is_directory(folder)) {
    throw UsageError("rollout: cannot write " + o.out_file.string() + ": the folder " +
                     folder.string() + " does not exist");
  }
}

}  // namespace

CLI::App* AddRolloutSubcommand(CLI::App* app, RolloutOptions* o) {
  auto* cmd = app->add_subcommand(
      "rollout", "Reproduce a saved DMP model offline; write the poses as a demonstration CSV");
  cmd->add_option("model", o->model_file, "Model file (valvesim learn)")->required();
  cmd->add_option("-o,--out", o->out_file, "CSV file to write")->required();
  cmd->add_option("--from", o->from,
                  "Start pose x,y,z,roll,pitch,yaw (m, rad; default: the model's mean start)");
  cmd->add_option("--duration", o->duration_s, "How long, s (default: 2 T)");
  cmd->add_option("--dt", o->dt_s, "Sample period, s")->capture_default_str();
  return cmd;
}

int RolloutCommand(const RolloutOptions& o, std::ostream& out) {
  const DmpModel model = LoadDmpModel(o.model_file);
  const double duration_s = o.duration_s.value_or(2.0 * model.duration_s);
  CheckOptions(o, duration_s);
  CheckOutputFile(o.out_file, "the rollout CSV");  // before any work (exit 2)
  CheckNotAnInput(o.out_file, {o.model_file});
  const Vec6 x0 = o.from.empty() ? model.start : ParsePose(o.from);
  const DmpRollout r = Rollout(model, x0, o.dt_s, duration_s);
  Demonstration d;
  d.source = "rollout of " + o.model_file.string() + (o.from.empty() ? "" : " from " + o.from);
  d.t_s = r.t_s;
  for (const Vec6& x : r.x) {
    d.p_VE_V_m.emplace_back(x.head<3>());
    d.rpy_VE_rad.emplace_back(x.tail<3>());
  }
  double worst_m = 0.0;
  for (std::size_t k = 0; k < r.x.size(); ++k) {
    if (r.tau_s[k] > model.duration_s) {
      worst_m = std::max(worst_m, (r.x[k].head<3>() - model.goal.head<3>()).norm());
    }
  }
  const DmpReport report = ReportOnDmp(model, o.dt_s);
  out << "valvesim rollout: " << o.model_file.string() << ", T = " << model.duration_s << " s\n";
  PrintDmpReport(model, report, out);
  const std::string problem = DmpReportProblem(model, report);
  out << "  checks            " << (problem.empty() ? "ok" : problem) << "\n"
      << "  this rollout      " << r.t_s.size() << " samples over " << r.t_s.back() << " s, ends "
      << (r.x.back().head<3>() - model.goal.head<3>()).norm() << " m and "
      << OrientationErrorDeg(r.x.back(), model.goal) << " deg from the goal; after T at most "
      << worst_m << " m from it\n";
  WriteDemonstrationCsv(o.out_file, d);
  out << "  written           " << o.out_file.string() << "\n";
  return kExitSuccess;
}

}  // namespace valvesim
