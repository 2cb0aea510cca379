// End to end: the scripted pilot teleoperates the arm in the full simulation (Bullet physics,
// rendered camera and vision, EKF-SLAM, hierarchical controller) and demonstrates the grasp;
// the DMP learned from its demonstrations then reproduces the task on its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "app/commands.hpp"
#include "app/episodes.hpp"
#include "scenarios/scenario_io.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using testing::ReadFile;
using testing::TempDir;

Scenario LoadDefaults(const TempDir& dir) {
  LoadOptions load;
  load.data_dir = testing::SourceDir();
  return LoadScenarioFile(dir.Write("pilot.json", R"({"sim": {"duration_s": 120}})"), load);
}

// Half way there: the first sample at half the start's distance from the grasp point.
Vec3 Halfway(const Demonstration& d) {
  const double half_m = d.p_VE_V_m.front().norm() / 2.0;
  for (const Vec3& p : d.p_VE_V_m) {
    if (p.norm() <= half_m) return p;
  }
  return d.p_VE_V_m.back();
}

TEST(PilotDemonstrations, FiveDemonstrationsGraspTheValveByTeleoperationEachItsOwnWay) {
  TempDir dir;
  const Scenario s = LoadDefaults(dir);
  std::ostringstream log;
  const std::vector<DemoRecord> demos = RecordDemonstrations(s, 5, log);
  ASSERT_EQ(demos.size(), 5u);
  for (std::size_t k = 0; k < demos.size(); ++k) {
    SCOPED_TRACE(::testing::Message() << "demonstration " << k);
    const RunSummary& m = demos[k].summary;
    EXPECT_EQ(m.outcome, "demonstrated") << m.reason;
    ASSERT_TRUE(m.success);
    // The gripper's test when it closes where the pilot stopped: within 1 cm and 2 deg.
    EXPECT_LE(*m.grasp_position_error_m, 0.01);
    EXPECT_LE(*m.grasp_orientation_error_deg, 2.0);
    EXPECT_LT(*m.max_contact_impulse_Ns, 1.0) << "the pilot bumped the panel";
    // A person's pace: neither instantaneous nor the pilot's timeout.
    EXPECT_GT(m.sim_time_s, 15.0);
    EXPECT_LT(m.sim_time_s, s.pilot.timeout_s);
    // The recording: from the start pose to the grasp point (the estimate, as the robot saw it).
    const Demonstration& demo = demos[k].demonstration;
    EXPECT_EQ(DemonstrationProblem(demo), "");
    EXPECT_GT(demo.p_VE_V_m.front().norm(), 0.15);
    EXPECT_LT(demo.p_VE_V_m.back().norm(), 0.012);
  }
  // Five people never move alike: half way to the valve, every two paths are >= 3 cm apart
  // (the spread of the paper's Fig. 10).
  double closest_m = 1e9;
  for (std::size_t i = 0; i < demos.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      closest_m = std::min(
          closest_m, (Halfway(demos[i].demonstration) - Halfway(demos[j].demonstration)).norm());
    }
  }
  std::printf("[ pilot ] closest two demonstrations half way: %.3f m\n", closest_m);
  EXPECT_GE(closest_m, 0.03);
}

TEST(PilotDemonstrations, TheDmpLearnedFromThePilotTurnsTheValve) {
  // No demonstration files: `valvesim run` records the pilot, learns, then reproduces.
  TempDir dir;
  const auto scenario = dir.Write(
      "learn.json", R"({"sim": {"duration_s": 120}, "demonstrations": {"pilot_count": 2}})");
  RunOptions o;
  o.scenario = scenario;
  o.out_dir = dir / "out";
  o.progress = false;
  std::ostringstream out;
  EXPECT_EQ(RunCommand(o, out), 0) << out.str();
  const Json m = Json::parse(ReadFile(dir / "out" / "metrics.json"));
  EXPECT_EQ(m["outcome"], "turned") << m.dump(2);
  EXPECT_EQ(m["demonstration_source"], "pilot");
  EXPECT_EQ(m["demonstrations"], 2);
  const Scenario defaults;
  EXPECT_LE(m["grasp_position_error_m"].get<double>(), defaults.task.grasp_position_tolerance_m);
  EXPECT_LE(m["grasp_orientation_error_deg"].get<double>(),
            defaults.task.grasp_angle_tolerance_deg);
  EXPECT_LT(m["rms_to_demo_mean_m"].get<double>(), 0.03);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "demos" / "demo_00.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "demos" / "demo_01.csv"));
}

}  // namespace
}  // namespace valvesim
