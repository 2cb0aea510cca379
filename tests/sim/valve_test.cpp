// Valves: breakaway and viscous friction, end stops; the grasp test and turning a held valve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/arm_ik.hpp"
#include "physics_test_support.hpp"
#include "sim/world.hpp"
#include "support/nominal_grasp.hpp"

namespace valvesim {
namespace {

using testing::EventField;
using testing::EventsOfType;
using testing::OpenWaterScenario;
using testing::RunFor;

// Applies `torque_Nm` to valve k for `seconds`.
void Torque(World* w, int k, double torque_Nm, double seconds) {
  const auto n = static_cast<int>(std::llround(seconds / 0.001));
  for (int i = 0; i < n; ++i) {
    w->AddValveTorque(k, torque_Nm);
    w->Step();
  }
}

TEST(Valve, DoesNotMoveBelowBreakawayTorque) {
  const Scenario s = OpenWaterScenario();
  World w(s);
  const double a0 = w.valve_angle_rad(1);
  Torque(&w, 1, 0.8 * s.panel.valves[1].breakaway_torque_Nm, 1.0);
  EXPECT_NEAR(w.valve_angle_rad(1), a0, 1e-9);
  Torque(&w, 1, -0.8 * s.panel.valves[1].breakaway_torque_Nm, 1.0);
  EXPECT_NEAR(w.valve_angle_rad(1), a0, 1e-9);
}

TEST(Valve, TurnsAboveBreakawayAtTheViscousRate) {
  const Scenario s = OpenWaterScenario();
  World w(s);
  const ValveParams& v = s.panel.valves[2];
  const double torque = 2.5;
  Torque(&w, 2, torque, 0.3);  // 15 viscous time constants I / c
  const double expected = (torque - v.breakaway_torque_Nm) / v.viscous_Nm_s_rad;
  std::printf(
      "[ measured ] valve rate at %.2f N m: %.5f rad/s, (tau - breakaway) / c = %.5f rad/s\n",
      torque, w.valve_rate_rad_s(2), expected);
  EXPECT_NEAR(w.valve_rate_rad_s(2) / expected, 1.0, 0.02);
  // Released, Coulomb friction brings it to rest and holds it.
  RunFor(&w, 0.5, s.sim.physics_dt_s);
  EXPECT_NEAR(w.valve_rate_rad_s(2), 0.0, 1e-9);
  // The valve frame follows the angle: x_V is the cross-bar at angle about z_P.
  const Pose3 expected_X_WV = s.panel.X_WP() * s.panel.X_PV(2, w.valve_angle_rad(2));
  EXPECT_LT((w.X_WV(2).translation() - expected_X_WV.translation()).norm(), 1e-9);
  EXPECT_LT((w.X_WV(2).linear() - expected_X_WV.linear()).norm(), 1e-9);
}

TEST(Valve, EndStopsLimitTheTravel) {
  Scenario s = OpenWaterScenario();
  s.panel.valves[0].has_end_stops = true;
  s.panel.valves[0].min_angle_deg = -10.0;
  s.panel.valves[0].max_angle_deg = 10.0;
  World w(s);
  Torque(&w, 0, 3.0, 1.0);
  EXPECT_NEAR(RadToDeg(w.valve_angle_rad(0)), 10.0, 0.3);
}

// The vehicle where the arm's nominal grasp puts E on valve 1's grasp point (R_VE = I), arm in
// that configuration plus `roll_offset_rad`.
Scenario AtValve(double roll_offset_rad) {
  Scenario s;
  StartAtNominalGrasp(&s, 1, DegToRad(s.panel.valves[1].initial_angle_deg), roll_offset_rad);
  return s;
}

TEST(Grasp, FailsOutsideThePositionToleranceWithAnEvent) {
  const Scenario s;  // the ready pose: E some way from every valve
  World w(s);
  const GraspCheck before = w.CheckGrasp();
  ASSERT_GT(before.position_error_m, s.task.grasp_position_tolerance_m);
  w.CloseGripper();
  RunFor(&w, 1.2, s.sim.physics_dt_s);
  std::vector<Event> events;
  w.DrainEvents(&events);
  const auto failed = EventsOfType(events, "grasp_failed");
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(EventField<std::string>(failed[0], "failed"), "position");
  EXPECT_NEAR(EventField<double>(failed[0], "position_error_m"), before.position_error_m, 1e-3);
  EXPECT_NE(EventField<std::string>(failed[0], "message").find("tolerance"), std::string::npos);
  EXPECT_TRUE(EventsOfType(events, "grasp").empty());
  EXPECT_EQ(w.gripper().phase, GripperPhase::kClosedEmpty);
  EXPECT_EQ(w.gripper().grasped_valve, -1);
  EXPECT_NEAR(w.gripper().gap_m, s.arm.gripper.closed_width_m, 1e-12);
}

TEST(Grasp, FailsOutsideTheAngleToleranceWithAnEvent) {
  const Scenario s = AtValve(DegToRad(20.0));
  World w(s);
  EXPECT_LT(w.CheckGrasp().position_error_m, 1e-9);
  w.CloseGripper();
  RunFor(&w, 1.2, s.sim.physics_dt_s);
  std::vector<Event> events;
  w.DrainEvents(&events);
  const auto failed = EventsOfType(events, "grasp_failed");
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_EQ(EventField<std::string>(failed[0], "failed"), "angle");
  EXPECT_EQ(EventField<std::int64_t>(failed[0], "valve"), 1);
  EXPECT_NEAR(EventField<double>(failed[0], "angle_error_deg"), 20.0, 0.1);
  EXPECT_NEAR(EventField<double>(failed[0], "bar_error_deg"), 20.0, 0.1);
  EXPECT_EQ(w.gripper().grasped_valve, -1);
}

TEST(Grasp, HeldValveTurnsWithTheWristAndStaysWhenReleased) {
  const Scenario s = AtValve(0.0);
  World w(s);
  w.CloseGripper();
  RunFor(&w, 1.0, s.sim.physics_dt_s);
  ASSERT_EQ(w.gripper().phase, GripperPhase::kGrasped);
  EXPECT_EQ(w.gripper().grasped_valve, 1);
  EXPECT_NEAR(w.gripper().gap_m, s.panel.crossbar_diameter_m, 1e-12);
  std::vector<Event> events;
  w.DrainEvents(&events);
  ASSERT_EQ(EventsOfType(events, "grasp").size(), 1u);
  EXPECT_LT(EventField<double>(EventsOfType(events, "grasp")[0], "position_error_m"), 1e-6);

  const double valve0 = w.valve_angle_rad(1);
  const ArmJoints q0 = w.joint_angles();
  const double turn = kPi / 2;
  const double roll0 = RpyFromRotation(w.vehicle().X_WB.linear()).x();
  w.SetJointTargets(ArmJoints(q0 + ArmJoints(0, 0, 0, turn)));
  RunFor(&w, 1.5, s.sim.physics_dt_s);
  // Mid-turn, the valve's friction reacts through the arm: the free vehicle rolls the other
  // way (z_V = x_B here) until its restoring moment carries that torque.
  const double rate = w.valve_rate_rad_s(1);
  const double friction =
      s.panel.valves[1].breakaway_torque_Nm + s.panel.valves[1].viscous_Nm_s_rad * rate;
  const double vehicle_roll = RpyFromRotation(w.vehicle().X_WB.linear()).x() - roll0;
  RunFor(&w, 2.5, s.sim.physics_dt_s);
  const double turned = w.valve_angle_rad(1) - valve0;
  std::printf(
      "[ measured ] wrist rolled %.4f rad, valve turned %.4f rad; mid-turn valve rate %.3f rad/s, "
      "friction %.3f N m, vehicle roll %.4f rad\n",
      w.joint_angles()[3] - q0[3], turned, rate, friction, vehicle_roll);
  EXPECT_NEAR(turned, turn, DegToRad(2.0));
  EXPECT_NEAR(rate, s.arm.roll.max_speed_rad_s, 0.02);
  EXPECT_LT(vehicle_roll, -0.1 * friction / 56.0);

  w.OpenGripper();
  RunFor(&w, 1.2, s.sim.physics_dt_s);
  w.DrainEvents(&events);
  ASSERT_EQ(EventsOfType(events, "release").size(), 1u);
  EXPECT_EQ(w.gripper().phase, GripperPhase::kOpen);
  const double released = w.valve_angle_rad(1);
  w.SetJointTargets(q0);  // rolling back with open jaws leaves the valve where it is
  RunFor(&w, 3.0, s.sim.physics_dt_s);
  EXPECT_NEAR(w.valve_angle_rad(1), released, 1e-9);
}

TEST(Grasp, AWristWeakerThanTheBreakawayTorqueCannotTurnTheValve) {
  Scenario s = AtValve(0.0);
  s.arm.roll.max_torque_Nm = 0.6 * s.panel.valves[1].breakaway_torque_Nm;
  World w(s);
  w.CloseGripper();
  RunFor(&w, 1.0, s.sim.physics_dt_s);
  ASSERT_EQ(w.gripper().phase, GripperPhase::kGrasped);
  const double valve0 = w.valve_angle_rad(1);
  w.SetJointTargets(ArmJoints(w.joint_angles() + ArmJoints(0, 0, 0, kPi / 2)));
  RunFor(&w, 3.0, s.sim.physics_dt_s);
  EXPECT_NEAR(w.valve_angle_rad(1), valve0, DegToRad(0.5));
}

}  // namespace
}  // namespace valvesim
