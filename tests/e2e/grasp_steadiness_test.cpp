// The grasp's orientation error comes from E moving while the jaws close: the approach axis of a
// 4-DoF arm follows E's position (~0.45 deg per mm near its stretched grasp configuration), and E
// moves when the pose the controller sees moves. Model-aided navigation (a quieter velocity, so a
// quieter vehicle) and the attitude filter (a quieter orientation), both opt-in
// (docs/architecture.md, Navigation), are for that. Over eight seeds of the nominal scenario with
// the detection model, they must beat the default constant-velocity filter on raw IMU samples
// clearly, on the mean and on the worst seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "app/episodes.hpp"
#include "sim/simulation.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

struct GraspErrors {
  double mean_deg = 0.0, worst_deg = 0.0, mean_mm = 0.0;
};

GraspErrors OverSeeds(const std::vector<std::string>& overrides) {
  LoadOptions load;
  load.data_dir = testing::SourceDir();
  load.overrides = overrides;
  load.overrides.push_back("camera/mode=\"model\"");
  const Scenario base =
      LoadSimulatedScenario(testing::SourceDir() / "scenarios" / "nominal.json", load);
  std::ostringstream log;
  ModelSource source;
  const DmpModel model = ObtainModel(base, log, &source);
  GraspErrors e;
  constexpr int kSeeds = 8;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    Scenario s = base;
    s.seed = static_cast<std::uint64_t>(seed);
    Simulation sim(s, {.mode = EpisodeSpec::Mode::kReproduce, .model = &model}, {});
    const RunSummary& r = sim.Run();
    EXPECT_TRUE(r.success) << r.outcome << ": " << r.reason;
    if (!r.success) continue;
    e.mean_deg += *r.grasp_orientation_error_deg / kSeeds;
    e.mean_mm += 1000.0 * *r.grasp_position_error_m / kSeeds;
    e.worst_deg = std::max(e.worst_deg, *r.grasp_orientation_error_deg);
  }
  return e;
}

TEST(GraspSteadiness, ModelAidedNavigationAndTheAttitudeFilterHoldEStillerAtTheGrasp) {
  const GraspErrors now =
      OverSeeds({"navigation/model_aided=true", "navigation/attitude_time_constant_s=1"});
  const GraspErrors raw = OverSeeds({});
  std::printf(
      "grasp orientation error mean / worst: %.2f / %.2f deg (position %.1f mm) against "
      "%.2f / %.2f deg (%.1f mm) with the constant-velocity filter on raw samples\n",
      now.mean_deg, now.worst_deg, now.mean_mm, raw.mean_deg, raw.worst_deg, raw.mean_mm);
  EXPECT_LT(now.mean_deg, 0.8 * raw.mean_deg);
  EXPECT_LT(now.worst_deg, 0.8 * raw.worst_deg);
  EXPECT_LT(now.mean_mm, raw.mean_mm);
}

}  // namespace
}  // namespace valvesim
