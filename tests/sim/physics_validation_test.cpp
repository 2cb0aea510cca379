// The cross-field checks the physics relies on (core/scenario.cpp, ValidateScenario): each
// names its JSON path and says what is wrong.
#include <gtest/gtest.h>

#include <string>

#include "core/scenario.hpp"

namespace valvesim {
namespace {

// The issue at `path`, or an empty one.
ScenarioIssue IssueAt(const Scenario& s, const std::string& path) {
  for (const ScenarioIssue& i : ValidateScenario(s)) {
    if (i.path == path) return i;
  }
  return {};
}

TEST(PhysicsValidation, DefaultsAreValid) { EXPECT_TRUE(ValidateScenario(Scenario{}).empty()); }

TEST(PhysicsValidation, ValveInertiaMustKeepTheViscousFrictionStable) {
  Scenario s;
  s.panel.valves[2].inertia_kgm2 = 1e-4;  // viscous 0.5 * dt 0.001 / 1e-4 = 5
  const ScenarioIssue i = IssueAt(s, "/panel/valves/2/inertia_kgm2");
  EXPECT_NE(i.message.find("expected inertia_kgm2 >= 2 * viscous_Nm_s_rad * sim.physics_dt_s"),
            std::string::npos)
      << i.message;
  EXPECT_NE(i.message.find("got inertia_kgm2 = 0.0001 < the bound = 0.001"), std::string::npos)
      << i.message;
}

TEST(PhysicsValidation, JawsMustBeAbleToCloseOnTheCrossBar) {
  Scenario s;
  s.panel.crossbar_diameter_m = 0.08;  // wider than the open jaws
  const ScenarioIssue i = IssueAt(s, "/panel/crossbar_diameter_m");
  EXPECT_NE(i.message.find("expected arm.gripper.closed_width_m < crossbar_diameter_m < "
                           "arm.gripper.open_width_m"),
            std::string::npos)
      << i.message;
  EXPECT_NE(i.message.find("got 0.08 with jaws from 0.01 to 0.06"), std::string::npos) << i.message;
}

TEST(PhysicsValidation, ThrustersMustControlFourAxes) {
  Scenario s;
  s.vehicle.thrusters.pop_back();  // no sway thruster
  const ScenarioIssue i = IssueAt(s, "/vehicle/thrusters");
  EXPECT_NE(i.message.find("got rank 3"), std::string::npos) << i.message;
}

TEST(PhysicsValidation, InitialValveAngleMustLieWithinItsEndStops) {
  Scenario s;
  s.panel.valves[0].has_end_stops = true;
  s.panel.valves[0].min_angle_deg = -10.0;
  s.panel.valves[0].max_angle_deg = 10.0;
  s.panel.valves[0].initial_angle_deg = 30.0;
  const ScenarioIssue i = IssueAt(s, "/panel/valves/0/initial_angle_deg");
  EXPECT_NE(i.message.find("got 30 outside the end stops [-10, 10] deg"), std::string::npos)
      << i.message;
}

TEST(PhysicsValidation, AddedMassMustBeIsotropic) {
  Scenario s;
  s.vehicle.added_mass_kg = Vec3(49.0, 60.0, 49.0);
  EXPECT_FALSE(IssueAt(s, "/vehicle/added_mass_kg").message.empty());
}

}  // namespace
}  // namespace valvesim
