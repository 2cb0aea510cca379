// A controller of one's own plugged in through EpisodeSpec::controller
// (core/end_effector_controller.hpp) takes the hierarchical controller's place.
#include "core/end_effector_controller.hpp"

#include <gtest/gtest.h>

#include "core/dmp.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/scenario_io.hpp"
#include "sim/simulation.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

// Holds the arm where it starts and asks the vehicle for no motion; reports 7 fallbacks.
class HoldingController final : public EndEffectorController {
 public:
  explicit HoldingController(const ArmJoints& q_hold) : q_hold_(q_hold) {}
  void Reset(const Pose3&) override { ++resets; }
  ControllerOutput Step(const DesiredEePose&, const ArmJoints&, const Pose3&) override {
    ++steps;
    ControllerOutput out;
    out.q_target = q_hold_;
    out.nu_B = BodyVelocity::Zero();
    out.station_keeping = false;
    return out;
  }
  std::int64_t ik_fallbacks() const override { return 7; }

  int steps = 0;
  int resets = 0;

 private:
  ArmJoints q_hold_;
};

class EndEffectorControllerTest : public ::testing::Test {
 protected:
  EndEffectorControllerTest() {
    LoadOptions options;
    options.data_dir = testing::SourceDir();
    options.overrides = {"camera/mode=model", "sim/duration_s=15"};
    scenario_ = LoadScenarioFile(testing::SourceDir() / "scenarios" / "nominal.json", options);
    std::vector<Demonstration> demos;
    for (const std::string& f : scenario_.demonstrations.files) {
      demos.push_back(ReadDemonstrationCsv(f));
    }
    model_ = LearnDmp(demos, scenario_.dmp);
  }
  Scenario scenario_;
  DmpModel model_;
};

TEST_F(EndEffectorControllerTest, AGivenControllerDrivesTheReachInsteadOfTheHierarchicalOne) {
  const ArmParams& arm = scenario_.arm;
  const ArmJoints q0(arm.slew.initial_rad, arm.elevation.initial_rad, arm.elbow.initial_rad,
                     arm.roll.initial_rad);
  HoldingController own(q0);
  Simulation with_own(
      scenario_, {.mode = EpisodeSpec::Mode::kReproduce, .model = &model_, .controller = &own}, {});
  const RunSummary& s_own = with_own.Run();
  Simulation with_default(scenario_, {.mode = EpisodeSpec::Mode::kReproduce, .model = &model_}, {});
  const RunSummary& s_default = with_default.Run();

  EXPECT_EQ(own.resets, 1);          // once, when the reach starts
  EXPECT_GT(own.steps, 200);         // 20 Hz over most of 15 s
  EXPECT_EQ(s_own.ik_fallbacks, 7);  // metrics.json's ik_fallbacks come from it
  // Its commands are the ones executed: the arm stays where it starts, the vehicle where it
  // is, while the hierarchical controller brings both toward the valve.
  EXPECT_LT((with_own.world().joint_angles() - q0).norm(), 0.02);
  EXPECT_GT((with_default.world().joint_angles() - q0).norm(), 0.1);
  EXPECT_LT(*s_own.vehicle_excursion_m, 0.05);
  EXPECT_GT(*s_default.vehicle_excursion_m, 0.1);
}

}  // namespace
}  // namespace valvesim
