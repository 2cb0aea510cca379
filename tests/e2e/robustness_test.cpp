// The intervention as a skill across the work area (README, "Work area"): twenty randomised
// episodes with the detection model, learning from the shipped pilot demonstrations, drawn with
// fixed seeds over displaced starts, the four valves, pushes, currents, detection faults and all
// of them together. Starts whose initial state touches the panel are bad scenarios (the loader's
// physics check says so) and are drawn again. At least 19 of the 20 must turn the valve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>

#include "app/commands.hpp"
#include "app/episodes.hpp"
#include "core/rng.hpp"
#include "sim/initial_state.hpp"
#include "sim/simulation.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

const char* const kConditions[] = {"start", "valve", "push", "current", "faults", "combined"};

void DrawStart(Rng& rng, double dxy_m, double dz_m, double dyaw_deg, Scenario* s) {
  s->vehicle.initial_position_W_m =
      Vec3(rng.Uniform(-dxy_m, dxy_m), rng.Uniform(-dxy_m, dxy_m), 5.0 + rng.Uniform(-dz_m, dz_m));
  s->vehicle.initial_rpy_deg = Vec3(0.0, 0.0, rng.Uniform(-dyaw_deg, dyaw_deg));
}

Vec3 HorizontalOfRandomDirection(Rng& rng, double lo, double hi) {
  const double a = rng.Uniform(0.0, 2.0 * kPi), m = rng.Uniform(lo, hi);
  return Vec3(m * std::cos(a), m * std::sin(a), 0.0);
}

void DrawPushes(Rng& rng, Scenario* s) {
  for (int i = 0; i < 2; ++i) {
    PushParams p;
    p.type = "impulse";
    p.frame = "world";
    p.start_s = rng.Uniform(5.0, 35.0);
    p.impulse_Ns = HorizontalOfRandomDirection(rng, 0.0, 30.0);
    s->perturbations.push_back(p);
  }
}

Scenario Draw(const Scenario& base, const std::string& condition, Rng& rng) {
  Scenario s = base;
  if (condition == "start" || condition == "combined") DrawStart(rng, 0.25, 0.15, 15.0, &s);
  if (condition == "valve") {
    s.task.valve_index = static_cast<int>(rng.Uniform(0.0, 4.0));
    DrawStart(rng, 0.1, 0.1, 0.0, &s);
  }
  if (condition == "push" || condition == "combined") DrawPushes(rng, &s);
  if (condition == "current" || condition == "combined") {
    s.current.model = "constant";
    s.current.velocity_W_m_s = HorizontalOfRandomDirection(rng, 0.05, 0.25);
  }
  if (condition == "faults") {
    s.sensors.detection_model.dropout_probability = 0.3;
    s.sensors.detection_model.outlier_probability = 0.05;
  }
  return s;
}

TEST(Robustness, TwentyRandomisedEpisodesAcrossTheWorkAreaTurnTheValve) {
  LoadOptions load;
  load.data_dir = testing::SourceDir();
  load.overrides = {"camera/mode=\"model\""};
  const Scenario base =
      LoadSimulatedScenario(testing::SourceDir() / "scenarios" / "nominal.json", load);
  std::ostringstream log;
  ModelSource source;
  const DmpModel model = ObtainModel(base, log, &source);

  Rng rng(20261216, "work_area");
  int succeeded = 0, rejected_starts = 0;
  std::map<std::string, int> outcomes;
  for (int i = 0; i < 20; ++i) {
    const std::string condition = kConditions[i % 6];
    Scenario s = Draw(base, condition, rng);
    while (!InitialStateIssues(s).empty()) {  // a start in contact: a bad scenario, not an episode
      ++rejected_starts;
      s = Draw(base, condition, rng);
    }
    s.seed = 5000 + static_cast<std::uint64_t>(i);
    Simulation sim(s, {.mode = EpisodeSpec::Mode::kReproduce, .model = &model}, {});
    const RunSummary& r = sim.Run();
    ++outcomes[r.outcome];
    std::printf("episode %2d %-8s %-12s grasp %5.1f mm %5.2f deg, turned %6.2f deg\n", i,
                condition.c_str(), r.outcome.c_str(), 1000.0 * r.grasp_position_error_m.value_or(0),
                r.grasp_orientation_error_deg.value_or(0), r.valve_turned_deg.value_or(0));
    if (!r.success) continue;
    ++succeeded;
    EXPECT_NEAR(*r.valve_turned_deg, s.task.turn_deg, s.task.turn_tolerance_deg);
    EXPECT_LE(*r.grasp_position_error_m, s.task.grasp_position_tolerance_m);
    EXPECT_LT(*r.max_contact_impulse_Ns, s.task.collision_impulse_Ns);
  }
  std::printf("%d of 20 turned the valve (%d starts in contact drawn again)\n", succeeded,
              rejected_starts);
  EXPECT_GE(succeeded, 19);
}

}  // namespace
}  // namespace valvesim
