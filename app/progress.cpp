#include "app/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/frames.hpp"

namespace valvesim {
namespace {

// "m:ss", or "h:mm:ss" from an hour on.
std::string Clock(double seconds) {
  const long total = std::lround(std::max(seconds, 0.0));
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60,
                  total % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", total / 60, total % 60);
  }
  return buffer;
}

}  // namespace

double ExpectedEpisodeSeconds(const Scenario& scenario, const DmpModel* model) {
  const double limit_s = scenario.sim.duration_s;
  if (!model) return limit_s;
  const double turn_s = DegToRad(std::abs(scenario.task.turn_deg)) / scenario.task.turn_rate_rad_s;
  const double expected_s =
      model->duration_s + scenario.task.grasp_settle_s + turn_s + kGraspAndReleaseAllowance_s;
  return std::min(expected_s, limit_s);
}

std::string ProgressLine(double t_s, double expected_s, double limit_s, std::string_view phase,
                         double wall_elapsed_s) {
  std::string eta = "ETA -";
  if (t_s > 0.0) {
    const double wall_per_sim = wall_elapsed_s / t_s;
    eta = t_s < expected_s ? "ETA " + Clock((expected_s - t_s) * wall_per_sim)
                           : "ETA <= " + Clock((limit_s - t_s) * wall_per_sim);
  }
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "  t = %6.1f s of ~%.1f s  %-15.*s %s", t_s, expected_s,
                static_cast<int>(std::min<std::size_t>(phase.size(), 40)), phase.data(),
                eta.c_str());
  return buffer;
}

}  // namespace valvesim
