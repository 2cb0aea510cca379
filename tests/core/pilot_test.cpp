#include "core/pilot.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"  // the hot paths allocate nothing
#include "core/arm_ik.hpp"
#include "core/hierarchical_controller.hpp"
#include "core/panel_model.hpp"
#include "core/teleop.hpp"
#include "support/kinematic_plant.hpp"

namespace valvesim {
namespace {

constexpr double kDt = 0.05;  // 20 Hz control

struct Recording {
  std::vector<double> t_s;
  std::vector<Pose3> X_VE;  // true pose of E in V at each tick
  bool succeeded = false;
  std::int64_t ik_fallbacks = 0;
  std::int64_t level_switches = 0;
  PilotPlan plan;
};

struct DemoSetup {
  int valve = 1;
  double valve_angle_rad = 0.0;
  Pose3 X_offset = Pose3::Identity();  // vehicle start relative to the nominal hover (B)
};

// One demonstration in closed loop: pilot -> teleop -> hierarchical controller -> kinematic
// plant. The plant's true state stands in for navigation, so observed X_VE = true X_VE.
Recording RecordDemo(std::uint64_t seed, int k, const DemoSetup& setup = {}) {
  const ArmParams arm;
  const PanelParams panel;
  const Pose3 X_WB0 = NominalHoverX_WB(arm, panel, setup.valve) * setup.X_offset;
  const Pose3 X_WV = panel.X_WP() * panel.X_PV(setup.valve, setup.valve_angle_rad);
  KinematicPlant plant(arm, KinematicPlantParams{}, X_WB0, InitialJoints(arm));
  HierarchicalController controller(arm, ControllerParams{});
  controller.Reset(X_WB0);
  Teleop teleop(plant.X_WE());
  Pilot pilot(PilotParams{}, seed, k);
  Recording rec;
  rec.plan = pilot.plan();
  for (int i = 0; i < 4000 && !pilot.done(); ++i) {
    const double t = i * kDt;
    const Pose3 X_WB = plant.X_WB();
    const Pose3 X_VE = X_WV.inverse() * plant.X_WE();
    rec.t_s.push_back(t);
    rec.X_VE.push_back(X_VE);
    const JoystickIncrement inc = pilot.Step(t, X_VE, (X_WB.inverse() * X_WV).linear());
    teleop.ApplyJoystick(inc, X_WB);
    const DesiredEePose request = teleop.Request(X_WB, plant.X_WE());
    const ControllerOutput out = controller.Step(request, plant.q(), X_WB);
    plant.Step(kDt, out.q_target, out.nu_B);
  }
  rec.succeeded = pilot.succeeded();
  rec.ik_fallbacks = controller.ik_fallbacks();
  rec.level_switches = controller.level_switches();
  return rec;
}

// The point halfway along the recorded path (by arc length).
Vec3 MidPath(const Recording& rec) {
  double total = 0.0;
  for (std::size_t i = 1; i < rec.X_VE.size(); ++i) {
    total += (rec.X_VE[i].translation() - rec.X_VE[i - 1].translation()).norm();
  }
  double run = 0.0;
  for (std::size_t i = 1; i < rec.X_VE.size(); ++i) {
    const double step = (rec.X_VE[i].translation() - rec.X_VE[i - 1].translation()).norm();
    if (run + step >= total / 2.0 && step > 0.0) {
      const double f = (total / 2.0 - run) / step;
      return (1 - f) * rec.X_VE[i - 1].translation() + f * rec.X_VE[i].translation();
    }
    run += step;
  }
  return rec.X_VE.back().translation();
}

// Position at half the demonstration's duration.
Vec3 MidTime(const Recording& rec) { return rec.X_VE[rec.X_VE.size() / 2].translation(); }

void ExpectGoodDemonstrations(const std::vector<Recording>& demos) {
  double worst_p = 0.0, worst_deg = 0.0, max_z = -1.0, min_mid = 1e9, min_mid_time = 1e9;
  for (std::size_t k = 0; k < demos.size(); ++k) {
    const Recording& d = demos[k];
    SCOPED_TRACE(::testing::Message() << "demo " << k);
    ASSERT_TRUE(d.succeeded);
    const Pose3& end = d.X_VE.back();
    worst_p = std::max(worst_p, end.translation().norm());
    worst_deg = std::max(worst_deg, RadToDeg(RotationAngle(end.linear())));
    // Depth beyond what the grasp needs (z_V > 0) or, when E started deeper (still far to the
    // side of the handle), beyond where it started.
    const double allowed_z = std::max(0.0, d.X_VE.front().translation().z());
    for (const Pose3& X : d.X_VE) max_z = std::max(max_z, X.translation().z() - allowed_z);
    for (std::size_t j = 0; j < k; ++j) {
      min_mid = std::min(min_mid, (MidPath(d) - MidPath(demos[j])).norm());
      min_mid_time = std::min(min_mid_time, (MidTime(d) - MidTime(demos[j])).norm());
    }
  }
  EXPECT_LT(worst_p, 0.01);
  EXPECT_LT(worst_deg, PilotParams{}.align_tolerance_deg + 0.5);  // its tolerance, plus lag
  EXPECT_GE(min_mid, 0.03);
  // Never closer to the panel than the grasp: E's depth along z_V stays <= 0 (1 mm slack for
  // the arm's joint-speed lag while the vehicle moves).
  EXPECT_LE(max_z, 0.001);
  EXPECT_GT(max_z, -0.01);  // ... and the insertion does reach the grasp depth
  ::testing::Test::RecordProperty("worst_final_position_m", std::to_string(worst_p));
  ::testing::Test::RecordProperty("worst_final_angle_deg", std::to_string(worst_deg));
  ::testing::Test::RecordProperty("min_pairwise_midpath_m", std::to_string(min_mid));
  ::testing::Test::RecordProperty("min_pairwise_midtime_m", std::to_string(min_mid_time));
  ::testing::Test::RecordProperty("max_depth_z_V_m", std::to_string(max_z));
}

TEST(Pilot, FiveDemonstrationsEndAtTheGraspAndDiffer) {
  std::vector<Recording> demos;
  for (int k = 0; k < 5; ++k) demos.push_back(RecordDemo(1, k));
  ExpectGoodDemonstrations(demos);
  // They also differ in timing and in what the pilot drew.
  for (int k = 1; k < 5; ++k) {
    EXPECT_NE(demos[k].t_s.size(), demos[0].t_s.size());
    EXPECT_NE(demos[k].plan.speed_m_s, demos[0].plan.speed_m_s);
  }
}

TEST(Pilot, HandlesTurnedBarsAndStartsAroundTheWorkArea) {
  // A different seed, cross-bar angles the jaws must turn to, and vehicle starts up to a few
  // cm and ~3 deg off the nominal hover (inside the work area).
  const double angles_deg[5] = {35.0, 90.0, -60.0, 10.0, 150.0};
  std::vector<Recording> demos;
  for (int k = 0; k < 5; ++k) {
    DemoSetup setup;
    setup.valve_angle_rad = DegToRad(angles_deg[k]);
    setup.X_offset =
        MakePose(Eigen::AngleAxisd(DegToRad(3.0 - 1.5 * k), Vec3::UnitZ()).toRotationMatrix(),
                 Vec3(0.01 * (k - 2), 0.015 * (2 - k), 0.01 * (k % 2)));
    demos.push_back(RecordDemo(7, k, setup));
  }
  ExpectGoodDemonstrations(demos);
}

TEST(Pilot, IsDeterministicPerSeedAndIndex) {
  const Recording a = RecordDemo(3, 2);
  const Recording b = RecordDemo(3, 2);
  ASSERT_EQ(a.X_VE.size(), b.X_VE.size());
  for (std::size_t i = 0; i < a.X_VE.size(); ++i) {
    ASSERT_EQ(a.X_VE[i].matrix(), b.X_VE[i].matrix()) << "tick " << i;
  }
  const Recording c = RecordDemo(4, 2);
  EXPECT_NE(a.X_VE.size(), c.X_VE.size());
}

TEST(Pilot, RejectsInvertedRangesWithTheFieldName) {
  PilotParams p;
  p.speed_max_m_s = 0.01;
  EXPECT_THAT(PilotParamsProblem(p), ::testing::HasSubstr("pilot.speed_max_m_s"));
  EXPECT_THROW(Pilot(p, 1, 0), std::invalid_argument);
  EXPECT_EQ(PilotParamsProblem(PilotParams{}), "");
}

TEST(Pilot, StepDoesNotAllocate) {
  Pilot pilot(PilotParams{}, 1, 0);
  const Mat3 R_BV = Mat3::Identity();
  Pose3 X_VE = MakePose(Mat3::Identity(), Vec3(0.19, 0.17, -0.03));
  g_allocations = 0;
  g_count_allocations = true;
  for (int i = 0; i < 400; ++i) {
    const JoystickIncrement inc = pilot.Step(i * kDt, X_VE, R_BV);
    X_VE.translation() += R_BV.transpose() * inc.dp_B_m;  // an ideal arm follows the stick
  }
  g_count_allocations = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_NE(pilot.phase(), PilotPhase::kWaiting);
}

TEST(Pilot, GivesUpAfterTheTimeout) {
  PilotParams p;
  p.timeout_s = 2.0;
  Pilot pilot(p, 1, 0);
  const Pose3 X_VE = MakePose(Mat3::Identity(), Vec3(0.1, 0.1, -0.05));
  for (int i = 0; i < 60; ++i) pilot.Step(i * kDt, X_VE, Mat3::Identity());
  EXPECT_TRUE(pilot.done());
  EXPECT_FALSE(pilot.succeeded());
  EXPECT_EQ(pilot.phase(), PilotPhase::kGaveUp);
}

}  // namespace
}  // namespace valvesim
